# Command-line tests of balance-region: exit codes, error messages naming the file and the
# field, empty stdout on error, the JSON output's shape. Driver: run_cli.cmake.
set(CLI_IN ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
set(CLI_DATA ${PROJECT_SOURCE_DIR}/tests/data)
set(CLI_OUT ${CMAKE_CURRENT_BINARY_DIR})

# balance_cli_test(name RC code [ARGS a b ...] [STDERR regex] [STDOUT regex] [STATUS s]
#                  [DIMENSION d] [METHOD m] [OUTPUT_FILE f] [SVG_FILE f])
function(balance_cli_test name)
  cmake_parse_arguments(C "" "RC;STDERR;STDOUT;STATUS;DIMENSION;METHOD;OUTPUT_FILE;SVG_FILE" "ARGS"
                        ${ARGN})
  string(JOIN "|" args ${C_ARGS})
  add_test(NAME cli_${name}
    COMMAND ${CMAKE_COMMAND}
      -DEXE=$<TARGET_FILE:balance-region>
      "-DARGS=${args}"
      -DEXPECT_RC=${C_RC}
      "-DSTDERR_REGEX=${C_STDERR}"
      "-DSTDOUT_REGEX=${C_STDOUT}"
      "-DEXPECT_STATUS=${C_STATUS}"
      "-DEXPECT_DIMENSION=${C_DIMENSION}"
      "-DEXPECT_METHOD=${C_METHOD}"
      "-DOUTPUT_FILE=${C_OUTPUT_FILE}"
      "-DSVG_FILE=${C_SVG_FILE}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS cli)
endfunction()
balance_test_programs(cli balance-region)

# --- command line ---------------------------------------------------------------------------
balance_cli_test(help RC 0 ARGS --help STDOUT "Usage: balance-region .*INPUT.*Exit codes: 0 ok.*surface")
balance_cli_test(version RC 0 ARGS --version STDOUT "^balance-region ${PROJECT_VERSION}\n$")
balance_cli_test(no_input RC 2 STDERR "missing INPUT")
balance_cli_test(unknown_option RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --frobnicate
                 STDERR "unknown option --frobnicate")
balance_cli_test(bad_method RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --method simplex
                 STDERR "--method 'simplex': expected one of projection\\|exact")
balance_cli_test(bad_friction_sides_option RC 2
                 ARGS ${CLI_DATA}/hrp4_two_feet.json --friction-sides 2
                 STDERR "--friction-sides '2': expected an integer in \\[3, 16\\]")
balance_cli_test(negative_tolerance RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --tolerance -1
                 STDERR "--tolerance")
balance_cli_test(non_numeric_tolerance RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --tolerance abc
                 STDERR "--tolerance 'abc': expected a number > 0")
balance_cli_test(zero_iterations RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --max-iterations 0
                 STDERR "--max-iterations")
balance_cli_test(missing_option_value RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --tolerance
                 STDERR "--tolerance needs a value")
balance_cli_test(nan_tolerance RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --tolerance=nan
                 STDERR "--tolerance 'nan': expected a number > 0")
balance_cli_test(fractional_iterations RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --max-iterations 1.5
                 STDERR "--max-iterations '1.5': expected an integer in \\[1, 100000000\\]")
balance_cli_test(static_takes_no_value RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json --static=yes
                 STDERR "--static takes no value")
balance_cli_test(two_inputs RC 2 ARGS ${CLI_DATA}/hrp4_two_feet.json ${CLI_DATA}/hrp4_box_pushing.json
                 STDERR "more than one INPUT")

# --- bad input files --------------------------------------------------------------------------
balance_cli_test(nonexistent_file RC 2 ARGS ${CLI_IN}/nonexistent.json
                 STDERR "nonexistent.json: cannot open file")
balance_cli_test(directory_input RC 2 ARGS ${CLI_IN} STDERR "is a directory")
balance_cli_test(missing_mass RC 2 ARGS ${CLI_IN}/missing_mass.json
                 STDERR "missing_mass.json: missing field 'mass'")
balance_cli_test(nan_literal RC 2 ARGS ${CLI_IN}/nan_literal.json
                 STDERR "nan_literal.json: malformed JSON \\(near field 'friction'\\).*line 4")
balance_cli_test(nan_string RC 2 ARGS ${CLI_IN}/nan_string.json
                 STDERR "nan_string.json: contacts\\[0\\]\\.position\\[1\\]: expected a number")
balance_cli_test(zero_normal RC 2 ARGS ${CLI_IN}/zero_normal.json
                 STDERR "zero_normal.json: contacts\\[1\\]\\.normal: zero vector")
balance_cli_test(fmin_gt_fmax RC 2 ARGS ${CLI_IN}/fmin_gt_fmax.json
                 STDERR "fmin_gt_fmax.json: contacts\\[0\\]\\.fmin \\(50\\) > fmax \\(10\\)")
balance_cli_test(negative_friction RC 2 ARGS ${CLI_IN}/negative_friction.json
                 STDERR "negative_friction.json: contacts\\[0\\]\\.friction: negative")
balance_cli_test(bad_friction_sides_file RC 2 ARGS ${CLI_IN}/bad_friction_sides.json
                 STDERR "friction_sides: 2 outside \\[3, 16\\]")
balance_cli_test(forty_contacts RC 2 ARGS ${CLI_IN}/forty_contacts.json
                 STDERR "forty_contacts.json: contacts: too many contacts \\(40 > compiled capacity 32\\)")
balance_cli_test(malformed_json RC 2 ARGS ${CLI_IN}/malformed.json
                 STDERR "malformed.json: malformed JSON")
balance_cli_test(xml_missing_position RC 2 ARGS ${CLI_IN}/missing_position.xml
                 STDERR "missing_position.xml:5: ContactPoint\\[0\\] 'contact_1': missing element <matrix name='position'>")
balance_cli_test(not_a_contact_set RC 2 ARGS ${CLI_IN}/not_a_contact_set.txt
                 STDERR "not_a_contact_set.txt: unrecognised format")
balance_cli_test(static_needs_vertical_gravity RC 2 ARGS ${CLI_IN}/tilted_gravity.json --static
                 STDERR "tilted_gravity.json: gravity: .* not along -z")

# --- computations (need compute_region) -------------------------------------------------------
balance_cli_test(two_feet_static RC 0 ARGS ${CLI_DATA}/hrp4_two_feet.json --static
                 STATUS ok DIMENSION 2 METHOD static)
balance_cli_test(two_feet_exact RC 0 ARGS ${CLI_DATA}/hrp4_two_feet.json
                 STATUS ok DIMENSION 3 METHOD exact)
balance_cli_test(two_feet_projection RC 0
                 ARGS ${CLI_DATA}/hrp4_two_feet.json --method projection --friction-sides 4
                 STATUS ok DIMENSION 3 METHOD projection)
balance_cli_test(box_pushing_exact_svg RC 0
                 ARGS ${CLI_DATA}/hrp4_box_pushing.json --svg ${CLI_OUT}/box_pushing.svg
                 STATUS ok DIMENSION 3 METHOD exact SVG_FILE ${CLI_OUT}/box_pushing.svg)
balance_cli_test(box_pushing_projection_output RC 0
                 ARGS ${CLI_DATA}/hrp4_box_pushing.json --method=projection --tolerance 1e-3
                      --output ${CLI_OUT}/box_pushing_projection.json
                 STATUS ok DIMENSION 3 METHOD projection
                 OUTPUT_FILE ${CLI_OUT}/box_pushing_projection.json)
balance_cli_test(two_feet_static_svg RC 0
                 ARGS --static --svg ${CLI_OUT}/two_feet_static.svg ${CLI_DATA}/hrp4_two_feet.json
                 STATUS ok DIMENSION 2 SVG_FILE ${CLI_OUT}/two_feet_static.svg)
balance_cli_test(xml_static RC 0 ARGS ${CLI_IN}/tripod.xml --static STATUS ok DIMENSION 2)
# Issue 12: a foot on a tilted step made the shadow-vertex sweep cycle (capacity exceeded,
# exit 4): every method and option must give a region.
balance_cli_test(tilted_step_exact RC 0 ARGS ${CLI_IN}/tilted_step.json
                 STATUS ok DIMENSION 3 METHOD exact)
balance_cli_test(tilted_step_exact_coarse RC 0 ARGS ${CLI_IN}/tilted_step.json --tolerance 1e-3
                 STATUS ok DIMENSION 3 METHOD exact)
balance_cli_test(tilted_step_exact_16_sides RC 0 ARGS ${CLI_IN}/tilted_step.json
                 --friction-sides 16 STATUS ok DIMENSION 3 METHOD exact)
balance_cli_test(tilted_step_static RC 0 ARGS ${CLI_IN}/tilted_step.json --static
                 STATUS ok DIMENSION 2 METHOD static)
balance_cli_test(tilted_step_static_projection RC 0
                 ARGS ${CLI_IN}/tilted_step.json --static --method projection
                 STATUS ok DIMENSION 2 METHOD static)
balance_cli_test(tilted_step_projection RC 0 ARGS ${CLI_IN}/tilted_step.json --method projection
                 STATUS ok DIMENSION 3 METHOD projection)
balance_cli_test(xml_exact RC 0 ARGS ${CLI_IN}/tripod.xml STATUS ok DIMENSION 3)
balance_cli_test(iteration_limit RC 0
                 ARGS ${CLI_DATA}/hrp4_box_pushing.json --method projection --max-iterations 1
                      --tolerance 1e-9
                 STATUS iteration_limit DIMENSION 3 STDERR "warning: .*iteration limit")
balance_cli_test(no_equilibrium RC 3 ARGS ${CLI_IN}/no_equilibrium.json
                 STDERR "no_equilibrium.json: no CoM position is in equilibrium for every acceleration")
balance_cli_test(no_equilibrium_static RC 3 ARGS ${CLI_IN}/no_equilibrium.json --static
                 STDERR "no CoM position")
balance_cli_test(unwritable_output RC 2
                 ARGS ${CLI_DATA}/hrp4_two_feet.json --static --output ${CLI_OUT}/no/such/dir/out.json
                 STDERR "out.json: cannot open for writing")
