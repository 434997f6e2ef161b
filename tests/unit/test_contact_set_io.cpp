// Tests of the contact-set I/O library (balance/tools): JSON and stabiliplus XML parsing, the
// bundled example contact sets, and the SVG writer (its output is parsed back as XML).
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "balance/region.hpp"
#include "contact_set_io.hpp"
#include "svg_writer.hpp"

namespace {

using balance::io::ContactSet;
using balance::io::IoResult;
using Eigen::Vector3d;

const std::string kRefDir = BALANCE_SHARED_DIR "/reference/stabiliplus-contact-sets";
const std::string kDataDir = BALANCE_SOURCE_DIR "/tests/data";

IoResult parse_json(const std::string& text, ContactSet* out = nullptr) {
  ContactSet local;
  return balance::io::parse_json_contact_set(text, "robot.json", out != nullptr ? *out : local);
}

IoResult parse_xml(const std::string& text, ContactSet* out = nullptr) {
  ContactSet local;
  return balance::io::parse_xml_contact_set(text, "robot.xml", out != nullptr ? *out : local);
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// ------------------------------------------------------------------------------------------
// JSON: valid input

TEST(JsonContactSet, FullFileParsesEveryField) {
  const std::string text = R"({
    "name": "test robot",
    "mass": 39.5,
    "gravity": [0.5, 0, -9.7],
    "friction_sides": 12,
    "com_bounds": {"min": [-0.5, -0.4, 0.2], "max": [0.6, 0.7, 1.5]},
    "accelerations": [[0.4, 0.3, -0.3], [-0.4, 0, 0.1]],
    "contacts": [
      {"name": "LeftFoot_0", "position": [0.1, 0.2, 0.0], "normal": [0, 0, 2],
       "friction": 0.7, "fmin": 1.5, "fmax": 400.0},
      {"name": "Wall", "position": [0.5, 0, 1], "normal": [-3, 0, 4], "friction": 0.25}
    ]})";
  ContactSet set;
  const IoResult r = parse_json(text, &set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  EXPECT_EQ(set.name, "test robot");
  EXPECT_EQ(p.mass_kg, 39.5);
  EXPECT_EQ(p.gravity_mps2, Vector3d(0.5, 0, -9.7));
  EXPECT_EQ(p.friction_sides, 12);
  ASSERT_EQ(p.com_accelerations_mps2.size(), 2);
  EXPECT_EQ(p.com_accelerations_mps2[0], Vector3d(0.4, 0.3, -0.3));
  EXPECT_EQ(p.com_accelerations_mps2[1], Vector3d(-0.4, 0, 0.1));
  ASSERT_EQ(p.contacts.size(), 2);
  ASSERT_EQ(set.contact_names.size(), 2u);
  EXPECT_EQ(set.contact_names[0], "LeftFoot_0");
  EXPECT_EQ(set.contact_names[1], "Wall");
  const balance::ContactPoint& c0 = p.contacts[0];
  EXPECT_EQ(c0.position_m, Vector3d(0.1, 0.2, 0.0));
  EXPECT_TRUE(c0.normal.isApprox(Vector3d(0, 0, 1), 1e-15));
  EXPECT_TRUE(c0.tangent1.isApprox(Vector3d(0, 1, 0), 1e-15));  // z x x = y
  EXPECT_EQ(c0.friction, 0.7);
  EXPECT_EQ(c0.fmin_N, 1.5);
  EXPECT_EQ(c0.fmax_N, 400.0);
  const balance::ContactPoint& c1 = p.contacts[1];
  EXPECT_TRUE(c1.normal.isApprox(Vector3d(-0.6, 0, 0.8), 1e-15));
  // (-0.6, 0, 0.8) x (1, 0, 0) = (0, 0.8, 0) -> (0, 1, 0)
  EXPECT_TRUE(c1.tangent1.isApprox(Vector3d(0, 1, 0), 1e-15));
  EXPECT_EQ(c1.fmin_N, 0.0);
  EXPECT_TRUE(std::isinf(c1.fmax_N) && c1.fmax_N > 0);
  // The CoM box: a . c <= b for the box corners, violated just outside.
  ASSERT_EQ(p.com_bounds.size(), 6);
  auto inside = [&](const Vector3d& c) {
    for (const balance::Halfspace3& h : p.com_bounds) {
      if (h.normal.dot(c) > h.offset + 1e-12) return false;
    }
    return true;
  };
  EXPECT_TRUE(inside(Vector3d(-0.5, -0.4, 0.2)));
  EXPECT_TRUE(inside(Vector3d(0.6, 0.7, 1.5)));
  EXPECT_FALSE(inside(Vector3d(0.61, 0, 1)));
  EXPECT_FALSE(inside(Vector3d(0, 0, 0.19)));
  EXPECT_TRUE(balance::check_problem(p).ok());
}

TEST(JsonContactSet, DefaultsOfOptionalFields) {
  ContactSet set;
  const IoResult r = parse_json(
      R"({"mass": 10, "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5}]})",
      &set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  EXPECT_EQ(p.gravity_mps2, Vector3d(0, 0, -9.81));
  EXPECT_EQ(p.friction_sides, 8);
  ASSERT_EQ(p.com_accelerations_mps2.size(), 1);
  EXPECT_EQ(p.com_accelerations_mps2[0], Vector3d::Zero());
  ASSERT_EQ(p.contacts.size(), 1);
  EXPECT_EQ(p.contacts[0].fmin_N, 0.0);
  EXPECT_TRUE(std::isinf(p.contacts[0].fmax_N));
  EXPECT_EQ(set.contact_names[0], "contact_0");
  // Default box min [-1, -1, 0], max [1, 1, 2]: check the six offsets per axis direction.
  std::map<std::pair<int, int>, double> offsets;  // (axis, sign) -> b
  for (const balance::Halfspace3& h : p.com_bounds) {
    for (int k = 0; k < 3; ++k) {
      if (std::abs(h.normal[k]) == 1.0) offsets[{k, h.normal[k] > 0 ? 1 : -1}] = h.offset;
    }
  }
  EXPECT_EQ(offsets.at({0, 1}), 1.0);
  EXPECT_EQ(offsets.at({0, -1}), 1.0);
  EXPECT_EQ(offsets.at({1, 1}), 1.0);
  EXPECT_EQ(offsets.at({1, -1}), 1.0);
  EXPECT_EQ(offsets.at({2, 1}), 2.0);
  EXPECT_EQ(offsets.at({2, -1}), 0.0);
}

TEST(JsonContactSet, NullFmaxMeansNoBound) {
  ContactSet set;
  const IoResult r = parse_json(
      R"({"mass": 10, "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.5,
          "fmin": 3, "fmax": null}]})",
      &set);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(std::isinf(set.problem.contacts[0].fmax_N));
  EXPECT_EQ(set.problem.contacts[0].fmin_N, 3.0);
}

TEST(JsonContactSet, SurfaceIsExpandedIntoItsVertices) {
  ContactSet set;
  const IoResult r = parse_json(R"({"mass": 39, "contacts": [
      {"name": "Foot", "position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.7},
      {"name": "Hand", "surface": [[0.4, -0.3, 0.7], [0.46, -0.3, 0.7], [0.46, -0.26, 0.7]],
       "normal": [0, 0, 5], "friction": 0.6, "fmin": 2, "fmax": 60}]})",
                                &set);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_EQ(set.problem.contacts.size(), 4);
  const std::vector<std::string> names = {"Foot", "Hand_0", "Hand_1", "Hand_2"};
  EXPECT_EQ(set.contact_names, names);
  const Vector3d expected[3] = {{0.4, -0.3, 0.7}, {0.46, -0.3, 0.7}, {0.46, -0.26, 0.7}};
  for (int k = 0; k < 3; ++k) {
    const balance::ContactPoint& c = set.problem.contacts[1 + k];
    EXPECT_EQ(c.position_m, expected[k]);
    EXPECT_TRUE(c.normal.isApprox(Vector3d::UnitZ(), 1e-15));
    EXPECT_EQ(c.friction, 0.6);
    EXPECT_EQ(c.fmin_N, 2.0);
    EXPECT_EQ(c.fmax_N, 60.0);
  }
}

TEST(JsonContactSet, ExactlyCapacityContactsIsAccepted) {
  std::string text = R"({"mass": 39, "contacts": [)";
  for (int i = 0; i < balance::kMaxContactPoints; ++i) {
    text += std::string(i ? "," : "") + "{\"position\": [" + std::to_string(0.01 * i) +
            ", 0, 0], \"normal\": [0, 0, 1], \"friction\": 0.5}";
  }
  text += "]}";
  ContactSet set;
  const IoResult r = parse_json(text, &set);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(set.problem.contacts.size(), balance::kMaxContactPoints);
}

TEST(JsonContactSet, FailureLeavesTheOutputUnchanged) {
  ContactSet set;
  set.name = "before";
  set.problem.mass_kg = 12.0;
  EXPECT_FALSE(parse_json(R"({"mass": -1, "contacts": []})", &set).ok);
  EXPECT_EQ(set.name, "before");
  EXPECT_EQ(set.problem.mass_kg, 12.0);
}

// ------------------------------------------------------------------------------------------
// JSON: each bad input gives ok = false and a message naming the file and the field.

struct BadCase {
  const char* what;
  std::string text;
  std::vector<std::string> expected;  // substrings of the message
};

std::string one_contact(const std::string& contact_fields,
                        const std::string& top = "\"mass\": 39") {
  return "{" + top + ", \"contacts\": [{" + contact_fields + "}]}";
}

const std::string kGood = R"("position": [0, 0, 0], "normal": [0, 0, 1], "friction": 0.7)";

std::vector<BadCase> json_bad_cases() {
  std::string forty = R"({"mass": 39, "contacts": [)";
  for (int i = 0; i < 40; ++i) forty += std::string(i ? "," : "") + "{" + kGood + "}";
  forty += "]}";
  std::string nine_acc = R"({"mass": 39, "accelerations": [)";
  for (int i = 0; i < 9; ++i) nine_acc += std::string(i ? "," : "") + "[0, 0, 0]";
  nine_acc += "], \"contacts\": [{" + kGood + "}]}";
  std::string two_surfaces = R"({"mass": 39, "contacts": [)";
  for (int s = 0; s < 2; ++s) {
    two_surfaces +=
        std::string(s ? "," : "") + R"({"normal": [0, 0, 1], "friction": 0.5, "surface": [)";
    for (int k = 0; k < 17; ++k) two_surfaces += std::string(k ? "," : "") + "[0, 0, 0]";
    two_surfaces += "]}";
  }
  two_surfaces += "]}";

  return {
      {"missing mass", R"({"contacts": [{)" + kGood + "}]}", {"missing field 'mass'"}},
      {"negative mass", one_contact(kGood, "\"mass\": -1"), {"mass", "> 0", "-1"}},
      {"zero mass", one_contact(kGood, "\"mass\": 0"), {"mass", "> 0"}},
      {"mass as string",
       one_contact(kGood, "\"mass\": \"39\""),
       {"mass", "expected a number", "string"}},
      {"mass null", one_contact(kGood, "\"mass\": null"), {"mass", "expected a number", "null"}},
      {"NaN literal",
       one_contact(R"("position": [0, 0, 0], "normal": [0, 0, 1], "friction": NaN)"),
       {"malformed JSON", "near field 'friction'", "line 1"}},
      {"NaN string",
       one_contact(R"("position": [0, 0, 0], "normal": [0, 0, 1], "friction": "NaN")"),
       {"contacts[0].friction", "expected a number, got string"}},
      {"boolean friction",
       one_contact(R"("position": [0, 0, 0], "normal": [0, 0, 1], "friction": true)"),
       {"contacts[0].friction", "boolean"}},
      {"infinite coordinate",
       one_contact(R"("position": [0, 0, 1e999], "normal": [0, 0, 1], "friction": 0.5)"),
       {"malformed JSON", "near field 'position'", "1e999"}},  // nlohmann: number overflow
      {"zero normal",
       R"({"mass": 39, "contacts": [{)" + kGood +
           R"(}, {"position": [1, 0, 0], "normal": [0, 0, 0], "friction": 0.7}]})",
       {"contacts[1].normal: zero vector"}},
      {"short normal",
       one_contact(R"("position": [0, 0, 0], "normal": [0, 1], "friction": 0.5)"),
       {"contacts[0].normal", "3 numbers", "2 elements"}},
      {"normal not an array",
       one_contact(R"("position": [0, 0, 0], "normal": 1, "friction": 0.5)"),
       {"contacts[0].normal", "3 numbers", "number"}},
      {"non-numeric coordinate",
       one_contact(R"("position": [0, "a", 0], "normal": [0, 0, 1], "friction": 0.5)"),
       {"contacts[0].position[1]", "expected a number"}},
      {"negative friction",
       one_contact(R"("position": [0, 0, 0], "normal": [0, 0, 1], "friction": -0.5)"),
       {"contacts[0].friction", "negative", "-0.5"}},
      {"fmin > fmax",
       one_contact(kGood + R"(, "fmin": 50, "fmax": 10)"),
       {"contacts[0].fmin (50) > fmax (10)"}},
      {"negative fmin", one_contact(kGood + R"(, "fmin": -1)"), {"contacts[0].fmin", "negative"}},
      {"negative fmax",
       one_contact(kGood + R"(, "fmax": -1)"),
       {"contacts[0].fmin (0) > fmax (-1)"}},
      {"fmax string", one_contact(kGood + R"(, "fmax": "big")"), {"contacts[0].fmax", "string"}},
      {"missing normal",
       one_contact(R"("position": [0, 0, 0], "friction": 0.5)"),
       {"contacts[0]", "missing field 'normal'"}},
      {"missing friction",
       one_contact(R"("position": [0, 0, 0], "normal": [0, 0, 1])"),
       {"contacts[0]", "missing field 'friction'"}},
      {"missing position",
       one_contact(R"("normal": [0, 0, 1], "friction": 0.5)"),
       {"contacts[0]", "missing field 'position'"}},
      {"position and surface",
       one_contact(kGood + R"(, "surface": [[0, 0, 0]])"),
       {"contacts[0]", "both 'position' and 'surface'"}},
      {"bad surface vertex",
       one_contact(R"("surface": [[0, 0, 0], [1, 0]], "normal": [0, 0, 1], "friction": 0.5)"),
       {"contacts[0].surface[1]", "3 numbers"}},
      {"empty surface",
       one_contact(R"("surface": [], "normal": [0, 0, 1], "friction": 0.5)"),
       {"contacts[0].surface", "empty"}},
      {"unknown contact field",
       one_contact(kGood + R"(, "fMax": 10)"),
       {"contacts[0]", "unknown field 'fMax'"}},
      {"name not a string", one_contact(kGood + R"(, "name": 3)"), {"contacts[0].name", "string"}},
      {"unknown top-level field",
       one_contact(kGood, "\"mass\": 39, \"masss\": 1"),
       {"unknown field 'masss'"}},
      {"40 contacts", forty, {"contacts", "too many contacts (40 > compiled capacity 32)"}},
      {"two surfaces of 17", two_surfaces, {"too many contacts (34 > compiled capacity 32)"}},
      {"missing contacts", R"({"mass": 39})", {"missing field 'contacts'"}},
      {"empty contacts", R"({"mass": 39, "contacts": []})", {"contacts", "empty"}},
      {"contacts not an array",
       R"({"mass": 39, "contacts": {}})",
       {"contacts", "expected an array"}},
      {"contact not an object",
       R"({"mass": 39, "contacts": [3]})",
       {"contacts[0]", "expected an object"}},
      {"friction_sides 2",
       one_contact(kGood, "\"mass\": 39, \"friction_sides\": 2"),
       {"friction_sides: 2 outside [3, 16]"}},
      {"friction_sides 17",
       one_contact(kGood, "\"mass\": 39, \"friction_sides\": 17"),
       {"friction_sides: 17 outside [3, 16]"}},
      {"friction_sides 8.5",
       one_contact(kGood, "\"mass\": 39, \"friction_sides\": 8.5"),
       {"friction_sides", "expected an integer", "8.5"}},
      {"friction_sides string",
       one_contact(kGood, "\"mass\": 39, \"friction_sides\": \"8\""),
       {"friction_sides", "expected an integer"}},
      {"zero gravity",
       one_contact(kGood, "\"mass\": 39, \"gravity\": [0, 0, 0]"),
       {"gravity: zero vector"}},
      {"gravity length",
       one_contact(kGood, "\"mass\": 39, \"gravity\": [0, -9.81]"),
       {"gravity", "3 numbers"}},
      {"9 accelerations",
       nine_acc,
       {"accelerations", "too many accelerations (9 > compiled capacity 8)"}},
      {"empty accelerations",
       one_contact(kGood, "\"mass\": 39, \"accelerations\": []"),
       {"accelerations", "empty"}},
      {"bad acceleration",
       one_contact(kGood, "\"mass\": 39, \"accelerations\": [[0, 0, 0], [1, 2]]"),
       {"accelerations[1]", "3 numbers"}},
      {"com box inverted",
       one_contact(kGood, R"("mass": 39, "com_bounds": {"min": [0, 0, 2], "max": [1, 1, 1]})"),
       {"com_bounds", "min[2] (2)", "max[2] (1)"}},
      {"com box missing max",
       one_contact(kGood, R"("mass": 39, "com_bounds": {"min": [0, 0, 0]})"),
       {"com_bounds", "missing field 'max'"}},
      {"com box unknown key",
       one_contact(kGood,
                   R"("mass": 39, "com_bounds": {"min": [0, 0, 0], "max": [1, 1, 1], "mid": 1})"),
       {"com_bounds", "unknown field 'mid'"}},
      {"top-level array", R"([1, 2])", {"top level", "array"}},
      {"truncated", R"({"mass": 39, "contacts": [)", {"malformed JSON"}},
      {"trailing comma", R"({"mass": 39,})", {"malformed JSON"}},
  };
}

TEST(JsonContactSet, EveryBadInputIsRejectedWithAPreciseMessage) {
  for (const BadCase& c : json_bad_cases()) {
    SCOPED_TRACE(c.what);
    ContactSet set;
    const IoResult r = parse_json(c.text, &set);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.message.rfind("robot.json: ", 0), 0u) << r.message;
    for (const std::string& e : c.expected) {
      EXPECT_TRUE(contains(r.message, e)) << "message: " << r.message << "\nexpected: " << e;
    }
  }
}

// ------------------------------------------------------------------------------------------
// Format detection and files

TEST(DetectFormat, ByFirstNonSpaceCharacter) {
  using balance::io::InputFormat;
  EXPECT_EQ(balance::io::detect_format("  \n\t{\"mass\": 1}"), InputFormat::kJson);
  EXPECT_EQ(balance::io::detect_format("\xEF\xBB\xBF<data/>"), InputFormat::kXml);
  EXPECT_EQ(balance::io::detect_format("\n <?xml version=\"1.0\"?>"), InputFormat::kXml);
  EXPECT_EQ(balance::io::detect_format("mass: 1"), InputFormat::kUnknown);
  EXPECT_EQ(balance::io::detect_format("   "), InputFormat::kUnknown);
  EXPECT_EQ(balance::io::detect_format(""), InputFormat::kUnknown);
}

TEST(LoadContactSet, FilesAreReadAndDispatchedByContent) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "balance_io_test";
  std::filesystem::create_directories(dir);
  // A JSON file named .xml: the content decides.
  const std::string path = (dir / "actually_json.xml").string();
  {
    std::ofstream f(path);
    f << "\n  " << one_contact(kGood);
  }
  ContactSet set;
  IoResult r = balance::io::load_contact_set(path, set);
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(set.problem.contacts.size(), 1);

  const std::string text_path = (dir / "notes.txt").string();
  {
    std::ofstream f(text_path);
    f << "mass = 39\n";
  }
  r = balance::io::load_contact_set(text_path, set);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.message, text_path)) << r.message;
  EXPECT_TRUE(contains(r.message, "unrecognised format")) << r.message;

  const std::string empty_path = (dir / "empty.json").string();
  { std::ofstream f(empty_path); }
  r = balance::io::load_contact_set(empty_path, set);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.message, "empty")) << r.message;

  const std::string missing = (dir / "does_not_exist.json").string();
  r = balance::io::load_contact_set(missing, set);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.message, missing + ": cannot open file")) << r.message;

  r = balance::io::load_contact_set(dir.string(), set);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(contains(r.message, "directory")) << r.message;
  std::filesystem::remove_all(dir);
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(balance::io::format_number(50.0), "50");
  EXPECT_EQ(balance::io::format_number(0.1), "0.1");
  EXPECT_EQ(balance::io::format_number(-0.5), "-0.5");
  const double x = 0.1 + 0.2;
  EXPECT_EQ(std::stod(balance::io::format_number(x)), x);
}

// ------------------------------------------------------------------------------------------
// stabiliplus XML

// Hand-derived columns of R = Rx(phi) Rz(theta) Rx(psi):
//   R e_z = Rx(phi) Rz(theta) (0, -s_psi, c_psi) = Rx(phi) (s_th s_psi, -c_th s_psi, c_psi)
//         = (s_th s_psi, -c_phi c_th s_psi - s_phi c_psi, -s_phi c_th s_psi + c_phi c_psi)
//   R e_x = Rx(phi) (c_th, s_th, 0) = (c_th, c_phi s_th, s_phi s_th)
Vector3d euler_normal(double phi, double theta, double psi) {
  return {std::sin(theta) * std::sin(psi),
          -std::cos(phi) * std::cos(theta) * std::sin(psi) - std::sin(phi) * std::cos(psi),
          -std::sin(phi) * std::cos(theta) * std::sin(psi) + std::cos(phi) * std::cos(psi)};
}
Vector3d euler_tangent(double phi, double theta, double /*psi*/) {
  return {std::cos(theta), std::cos(phi) * std::sin(theta), std::sin(phi) * std::sin(theta)};
}

std::string xml_contact(const std::string& name, const std::string& body) {
  return "<ContactPoint name='" + name + "'>" + body + "</ContactPoint>\n";
}

const std::string kXmlPosition =
    "<matrix name='position' row='3' column='1'><line><v>0.5</v></line><line><v> -0.25 </v></line>"
    "<line><v>1.0</v></line></matrix>";

std::string xml_doc(const std::string& robot_body, const std::string& after = "") {
  return "<?xml version=\"1.0\"?>\n<data>\n<robot name='r'>\n" + robot_body + "</robot>\n" + after +
         "</data>\n";
}

TEST(XmlContactSet, EulerAnglesGiveNormalAndTangent) {
  const double phi = 0.3, theta = -0.7, psi = 1.1;
  const std::string text =
      xml_doc("<Mass mass='42.5'/><NumFeet n_feet='1'/>" +
              xml_contact("c", "<friction mu='0.6'/><flim fmax='250' fmin='2'/>" + kXmlPosition +
                                   "<rotation phi='0.3' theta='-0.7' psi='1.1'/>"));
  ContactSet set;
  const IoResult r = parse_xml(text, &set);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(set.name, "r");
  EXPECT_EQ(set.problem.mass_kg, 42.5);
  ASSERT_EQ(set.problem.contacts.size(), 1);
  const balance::ContactPoint& c = set.problem.contacts[0];
  EXPECT_EQ(c.position_m, Vector3d(0.5, -0.25, 1.0));
  EXPECT_TRUE(c.normal.isApprox(euler_normal(phi, theta, psi), 1e-12)) << c.normal.transpose();
  EXPECT_TRUE(c.tangent1.isApprox(euler_tangent(phi, theta, psi), 1e-12)) << c.tangent1.transpose();
  EXPECT_EQ(c.friction, 0.6);
  EXPECT_EQ(c.fmax_N, 250.0);
  EXPECT_EQ(c.fmin_N, 2.0);
  EXPECT_EQ(set.contact_names, std::vector<std::string>{"c"});
  // No <accelerations>: a = 0, gravity (0, 0, -9.81).
  ASSERT_EQ(set.problem.com_accelerations_mps2.size(), 1);
  EXPECT_EQ(set.problem.com_accelerations_mps2[0], Vector3d::Zero());
  EXPECT_EQ(set.problem.gravity_mps2, Vector3d(0, 0, -9.81));
}

TEST(XmlContactSet, RotationMatrixIsReadRowByRow) {
  // Rotation of +90 degrees about x, rows (1 0 0), (0 0 -1), (0 1 0): its third column is
  // (0, -1, 0) while its third row is (0, 1, 0); the first column is (1, 0, 0).
  const std::string rot =
      "<matrix name='rotation' row='3' column='3'>"
      "<line><v>1</v><v>0</v><v>0</v></line>"
      "<line><v>0</v><v>0</v><v>-1</v></line>"
      "<line><v>0</v><v>1</v><v>0</v></line></matrix>";
  ContactSet set;
  const IoResult r =
      parse_xml(xml_doc(xml_contact("wall", "<friction mu='0.5'/>" + kXmlPosition + rot)), &set);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(set.problem.contacts[0].normal.isApprox(Vector3d(0, -1, 0), 1e-15));
  EXPECT_TRUE(set.problem.contacts[0].tangent1.isApprox(Vector3d(1, 0, 0), 1e-15));
}

TEST(XmlContactSet, DefaultsCommentsAndAccelerationMapping) {
  const std::string text = xml_doc(
      xml_contact("a",
                  "<friction mu='0.5'/>" + kXmlPosition + "<rotation phi='0' theta='0' psi='0'/>") +
          "<!-- " + xml_contact("commented", "<friction mu='0.5'/>") + " -->\n",
      "<accelerations>\n"
      "<matrix name='g0' row='3' column='1'><line><v>0.42</v></line><line><v>-0.3</v></line>"
      "<line><v>-9.81</v></line></matrix>\n"
      "<!-- <matrix name='gx' row='3' column='1'><line><v>5</v></line><line><v>5</v></line>"
      "<line><v>5</v></line></matrix> -->\n"
      "<matrix name='g1' row='3' column='1'><line><v>0</v></line><line><v>0</v></line>"
      "<line><v>-10.23</v></line></matrix>\n"
      "</accelerations>\n");
  ContactSet set;
  const IoResult r = parse_xml(text, &set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  EXPECT_EQ(p.mass_kg, 1.0);  // no <Mass>
  ASSERT_EQ(p.contacts.size(), 1);
  EXPECT_EQ(p.contacts[0].fmax_N, 1000.0);  // no <flim>
  EXPECT_EQ(p.contacts[0].fmin_N, 0.0);
  EXPECT_TRUE(p.contacts[0].normal.isApprox(Vector3d::UnitZ(), 1e-15));
  EXPECT_EQ(p.gravity_mps2, Vector3d(0, 0, -9.81));
  // v = gravity - a  =>  a = (0, 0, -9.81) - v.
  ASSERT_EQ(p.com_accelerations_mps2.size(), 2);
  EXPECT_TRUE(p.com_accelerations_mps2[0].isApprox(Vector3d(-0.42, 0.3, 0.0), 1e-15));
  EXPECT_NEAR(p.com_accelerations_mps2[1].z(), 0.42, 1e-12);
  EXPECT_EQ(p.com_accelerations_mps2[1].x(), 0.0);
  EXPECT_EQ(p.com_bounds.size(), 6);
}

std::vector<BadCase> xml_bad_cases() {
  const std::string euler = "<rotation phi='0' theta='0' psi='0'/>";
  const std::string ok_body = "<friction mu='0.5'/>" + kXmlPosition + euler;
  std::string many;
  for (int i = 0; i < 33; ++i)
    many += xml_contact(std::string("c").append(std::to_string(i)), ok_body);
  std::string nine_acc = "<accelerations>";
  for (int i = 0; i < 9; ++i) {
    nine_acc +=
        "<matrix><line><v>0</v></line><line><v>0</v></line><line><v>-9.81</v></line></matrix>";
  }
  nine_acc += "</accelerations>";
  return {
      {"malformed", "<data><robot></data>", {"malformed XML"}},
      {"root", "<robots/>", {"expected <data>"}},
      {"no robot", "<data><accelerations/></data>", {"accelerations", "empty"}},
      {"no robot at all", "<data></data>", {"missing element <robot>"}},
      {"missing position",
       xml_doc(xml_contact("c1", "<friction mu='0.5'/>" + euler)),
       {"ContactPoint[0] 'c1'", "matrix name='position'"}},
      {"missing friction",
       xml_doc(xml_contact("c1", kXmlPosition + euler)),
       {"ContactPoint[0] 'c1'", "<friction"}},
      {"missing mu",
       xml_doc(xml_contact("c1", "<friction/>" + kXmlPosition + euler)),
       {"ContactPoint[0] 'c1'", "friction", "missing attribute 'mu'"}},
      {"negative mu",
       xml_doc(xml_contact("c1", "<friction mu='-1'/>" + kXmlPosition + euler)),
       {"ContactPoint[0] 'c1'", "friction mu", "negative"}},
      {"bad number",
       xml_doc(xml_contact("c1",
                           "<friction mu='0.5'/><matrix name='position'><line><v>abc</v></line>"
                           "<line><v>0</v></line><line><v>0</v></line></matrix>" +
                               euler)),
       {"ContactPoint[0] 'c1'", "matrix 'position' line 1", "'abc' is not a number"}},
      {"nan number",
       xml_doc(xml_contact("c1", "<friction mu='nan'/>" + kXmlPosition + euler)),
       {"friction mu", "not a finite number"}},
      {"two lines",
       xml_doc(xml_contact("c1",
                           "<friction mu='0.5'/><matrix name='position'><line><v>0</v></line>"
                           "<line><v>0</v></line></matrix>" +
                               euler)),
       {"matrix 'position'", "expected 3 <line>, got 2"}},
      {"fmin > fmax",
       xml_doc(xml_contact(
           "c1", "<friction mu='0.5'/><flim fmax='10' fmin='50'/>" + kXmlPosition + euler)),
       {"ContactPoint[0] 'c1'", "flim fmin (50) > fmax (10)"}},
      {"negative fmin",
       xml_doc(xml_contact("c1", "<friction mu='0.5'/><flim fmin='-5'/>" + kXmlPosition + euler)),
       {"flim fmin", "negative"}},
      {"mass", xml_doc("<Mass mass='-1'/>" + xml_contact("c1", ok_body)), {"Mass mass", "> 0"}},
      {"mass missing attribute",
       xml_doc("<Mass/>" + xml_contact("c1", ok_body)),
       {"Mass", "missing attribute 'mass'"}},
      {"NumFeet mismatch",
       xml_doc("<NumFeet n_feet='2'/>" + xml_contact("c1", ok_body)),
       {"NumFeet n_feet", "2", "1 <ContactPoint>"}},
      {"unknown element",
       xml_doc(xml_contact("c1", ok_body + "<frcition mu='1'/>")),
       {"ContactPoint[0] 'c1'", "unknown element <frcition>"}},
      {"unknown robot element",
       xml_doc("<Masss mass='1'/>" + xml_contact("c1", ok_body)),
       {"unknown element <Masss>"}},
      {"missing orientation",
       xml_doc(xml_contact("c1", "<friction mu='0.5'/>" + kXmlPosition)),
       {"ContactPoint[0] 'c1'", "missing orientation"}},
      {"missing psi",
       xml_doc(xml_contact(
           "c1", "<friction mu='0.5'/>" + kXmlPosition + "<rotation phi='0' theta='0'/>")),
       {"rotation", "missing attribute 'psi'"}},
      {"not a rotation",
       xml_doc(xml_contact("c1", "<friction mu='0.5'/>" + kXmlPosition +
                                     "<matrix name='rotation'><line><v>1</v><v>0</v><v>0</v></line>"
                                     "<line><v>0</v><v>2</v><v>0</v></line>"
                                     "<line><v>0</v><v>0</v><v>1</v></line></matrix>")),
       {"matrix 'rotation'", "not a rotation"}},
      {"constrained",
       xml_doc(xml_contact("c1", ok_body + "<contactType type='constrained'/>")),
       {"contactType 'constrained' is not supported"}},
      {"33 contacts", xml_doc(many), {"too many contacts (33 > compiled capacity 32)"}},
      {"9 accelerations",
       xml_doc(xml_contact("c1", ok_body), nine_acc),
       {"too many accelerations (9 > compiled capacity 8)"}},
      {"acceleration matrix",
       xml_doc(xml_contact("c1", ok_body),
               "<accelerations><matrix><line><v>0</v></line></matrix></accelerations>"),
       {"accelerations: matrix[0]", "expected 3 <line>, got 1"}},
  };
}

TEST(XmlContactSet, EveryBadInputIsRejectedWithAPreciseMessage) {
  for (const BadCase& c : xml_bad_cases()) {
    SCOPED_TRACE(c.what);
    ContactSet set;
    const IoResult r = parse_xml(c.text, &set);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.message.rfind("robot.xml", 0), 0u) << r.message;
    for (const std::string& e : c.expected) {
      EXPECT_TRUE(contains(r.message, e)) << "message: " << r.message << "\nexpected: " << e;
    }
  }
}

TEST(XmlContactSet, MessagesCarryTheLineNumber) {
  const std::string text =
      "<data>\n<robot>\n" +
      xml_contact("c1", "<friction mu='0.5'/>\n<flim fmax='10' fmin='50'/>" + kXmlPosition +
                            "<rotation phi='0' theta='0' psi='0'/>") +
      "</robot>\n</data>\n";
  const IoResult r = parse_xml(text);
  ASSERT_FALSE(r.ok);
  EXPECT_EQ(r.message.rfind("robot.xml:4: ", 0), 0u) << r.message;  // <flim> is on line 4
}

// The six stabiliplus reference files.
TEST(StabiliplusReferenceFiles, AllParse) {
  if (!std::filesystem::is_directory(kRefDir)) {
    GTEST_SKIP() << "shared reference directory " << kRefDir << " is absent";
  }
  struct Expected {
    const char* file;
    int contacts;
    double mass;
    int accelerations;
  };
  const Expected files[] = {{"robot_1.xml", 3, 1.0, 1},  {"robot_2.xml", 3, 1.0, 4},
                            {"robot_3.xml", 3, 1.0, 1},  {"robot_4.xml", 3, 1.0, 1},
                            {"robot_8.xml", 4, 40.0, 6}, {"proto2_pushUp.xml", 16, 50.0, 1}};
  for (const Expected& e : files) {
    SCOPED_TRACE(e.file);
    ContactSet set;
    const IoResult r = balance::io::load_contact_set(kRefDir + "/" + e.file, set);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_EQ(set.problem.contacts.size(), e.contacts);
    EXPECT_EQ(set.contact_names.size(), static_cast<std::size_t>(e.contacts));
    EXPECT_EQ(set.problem.mass_kg, e.mass);
    EXPECT_EQ(set.problem.com_accelerations_mps2.size(), e.accelerations);
    EXPECT_TRUE(balance::check_problem(set.problem).ok());
  }
}

TEST(StabiliplusReferenceFiles, Robot1ContactFramesByHand) {
  if (!std::filesystem::is_directory(kRefDir)) {
    GTEST_SKIP() << "shared reference directory " << kRefDir << " is absent";
  }
  ContactSet set;
  const IoResult r = balance::io::load_contact_set(kRefDir + "/robot_1.xml", set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  // contact_2: position (0.86603, -0.5, 0), phi = 0, theta = 1.04720, psi = 0.78540.
  // R = Rz(theta) Rx(psi): normal = (s_th s_psi, -c_th s_psi, c_psi), t1 = (c_th, s_th, 0).
  const double th = 1.04720, ps = 0.78540;
  const Vector3d n2(std::sin(th) * std::sin(ps), -std::cos(th) * std::sin(ps), std::cos(ps));
  EXPECT_EQ(set.contact_names[1], "contact_2");
  EXPECT_TRUE(p.contacts[1].position_m.isApprox(Vector3d(0.86603, -0.5, 0.0), 1e-15));
  EXPECT_TRUE(p.contacts[1].normal.isApprox(n2, 1e-12)) << p.contacts[1].normal.transpose();
  EXPECT_TRUE(p.contacts[1].tangent1.isApprox(Vector3d(std::cos(th), std::sin(th), 0), 1e-12));
  // About (0.61237, -0.35355, 0.70711) for theta ~ pi/3, psi ~ pi/4.
  EXPECT_NEAR(p.contacts[1].normal.x(), 0.61237, 1e-4);
  EXPECT_NEAR(p.contacts[1].normal.y(), -0.35355, 1e-4);
  EXPECT_NEAR(p.contacts[1].normal.z(), 0.70711, 1e-4);
  // contact_1: phi = -0.78540 only: normal = Rx(phi) e_z = (0, -s_phi, c_phi) ~ (0, 0.707, 0.707).
  const double ph = -0.78540;
  EXPECT_TRUE(p.contacts[0].normal.isApprox(Vector3d(0, -std::sin(ph), std::cos(ph)), 1e-12));
  EXPECT_EQ(p.contacts[0].fmax_N, 10.0);
  EXPECT_EQ(p.contacts[0].friction, 0.5);
}

TEST(StabiliplusReferenceFiles, Robot8AccelerationsAndBounds) {
  if (!std::filesystem::is_directory(kRefDir)) {
    GTEST_SKIP() << "shared reference directory " << kRefDir << " is absent";
  }
  ContactSet set;
  const IoResult r = balance::io::load_contact_set(kRefDir + "/robot_8.xml", set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  // Gravito-inertial vectors (0.42, 0.42, -9.81) ... (0, 0, -9.38): a = (0, 0, -9.81) - v.
  const Vector3d expected[6] = {{-0.42, -0.42, 0}, {-0.42, 0.42, 0}, {0.42, 0.42, 0},
                                {0.42, -0.42, 0},  {0, 0, 0.42},     {0, 0, -0.43}};
  ASSERT_EQ(p.com_accelerations_mps2.size(), 6);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR((p.com_accelerations_mps2[k] - expected[k]).norm(), 0.0, 1e-12) << k;
  }
  EXPECT_EQ(p.contacts[0].fmin_N, 1.0);
  EXPECT_EQ(p.contacts[0].fmax_N, 200.0);
  EXPECT_EQ(p.contacts[1].fmax_N, 500.0);
  // contact_1: phi = 1.5708: normal = (0, -sin(phi), cos(phi)) ~ (0, -1, 0).
  EXPECT_NEAR(p.contacts[0].normal.y(), -1.0, 1e-8);
}

// ------------------------------------------------------------------------------------------
// The bundled example contact sets (README command, benchmark).

TEST(ExampleContactSets, Hrp4TwoFeet) {
  ContactSet set;
  const IoResult r = balance::io::load_contact_set(kDataDir + "/hrp4_two_feet.json", set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  EXPECT_EQ(p.mass_kg, 39.0);
  ASSERT_EQ(p.contacts.size(), 8);
  double xmin = 1e9, xmax = -1e9;
  for (int i = 0; i < 8; ++i) {
    const balance::ContactPoint& c = p.contacts[i];
    EXPECT_EQ(c.normal, Vector3d::UnitZ());
    EXPECT_EQ(c.position_m.z(), 0.0);
    EXPECT_EQ(c.friction, 0.7);
    EXPECT_EQ(c.fmax_N, 400.0);
    // Left foot (first four) centred at y = +0.095, right foot at y = -0.095; sole 0.225 x 0.125.
    const double yc = i < 4 ? 0.095 : -0.095;
    EXPECT_NEAR(std::abs(c.position_m.y() - yc), 0.0625, 1e-12) << set.contact_names[i];
    EXPECT_NEAR(std::abs(c.position_m.x()), 0.1125, 1e-12) << set.contact_names[i];
    xmin = std::min(xmin, c.position_m.x());
    xmax = std::max(xmax, c.position_m.x());
  }
  EXPECT_NEAR(xmax - xmin, 0.225, 1e-12);
  EXPECT_EQ(set.contact_names[0].rfind("LeftFoot", 0), 0u);
  EXPECT_EQ(set.contact_names[4].rfind("RightFoot", 0), 0u);
}

TEST(ExampleContactSets, Hrp4BoxPushing) {
  ContactSet set;
  const IoResult r = balance::io::load_contact_set(kDataDir + "/hrp4_box_pushing.json", set);
  ASSERT_TRUE(r.ok) << r.message;
  const balance::BalanceProblem& p = set.problem;
  EXPECT_EQ(p.mass_kg, 39.0);
  ASSERT_EQ(p.contacts.size(), 17);
  int feet = 0, right_hand = 0, left_hand = 0;
  for (int i = 0; i < p.contacts.size(); ++i) {
    const balance::ContactPoint& c = p.contacts[i];
    const std::string& name = set.contact_names[static_cast<std::size_t>(i)];
    if (name.rfind("LeftFoot", 0) == 0 || name.rfind("RightFoot", 0) == 0) {
      ++feet;
      EXPECT_EQ(c.normal, Vector3d::UnitZ());
      EXPECT_EQ(c.position_m.z(), 0.0);
    } else if (name.rfind("RightHand", 0) == 0) {
      ++right_hand;  // on a 70 cm table, 40 cm ahead, 30 cm to the right
      EXPECT_EQ(c.normal, Vector3d::UnitZ());
      EXPECT_NEAR(c.position_m.z(), 0.70, 1e-12);
      EXPECT_NEAR(c.position_m.x(), 0.40, 0.05);
      EXPECT_NEAR(c.position_m.y(), -0.30, 0.05);
    } else if (name.rfind("LeftHand", 0) == 0) {
      ++left_hand;  // pushing the side of a box at 85 cm, 40 cm ahead, 30 cm to the left
      EXPECT_EQ(c.normal, Vector3d(-1, 0, 0));
      EXPECT_NEAR(c.position_m.x(), 0.40, 1e-12);
      EXPECT_NEAR(c.position_m.y(), 0.30, 0.05);
      EXPECT_NEAR(c.position_m.z(), 0.85, 0.05);
    } else {
      ADD_FAILURE() << "unexpected contact " << name;
    }
  }
  EXPECT_EQ(feet, 8);
  EXPECT_EQ(right_hand, 5);
  EXPECT_EQ(left_hand, 4);
  // The 8 vertices of the box +-0.4 (x), +-0.3 (y), +-0.3 (z) m/s^2, each once.
  ASSERT_EQ(p.com_accelerations_mps2.size(), 8);
  std::set<int> corners;
  for (const Vector3d& a : p.com_accelerations_mps2) {
    EXPECT_NEAR(std::abs(a.x()), 0.4, 1e-12);
    EXPECT_NEAR(std::abs(a.y()), 0.3, 1e-12);
    EXPECT_NEAR(std::abs(a.z()), 0.3, 1e-12);
    corners.insert((a.x() > 0) + 2 * (a.y() > 0) + 4 * (a.z() > 0));
  }
  EXPECT_EQ(corners.size(), 8u);
}

// ------------------------------------------------------------------------------------------
// SVG writer: the output is parsed back as XML.

struct SvgDoc {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* root = nullptr;
};

void parse_svg(const std::string& svg, SvgDoc* out) {
  ASSERT_EQ(out->doc.Parse(svg.c_str(), svg.size()), tinyxml2::XML_SUCCESS) << out->doc.ErrorStr();
  out->root = out->doc.RootElement();
  ASSERT_NE(out->root, nullptr);
  EXPECT_STREQ(out->root->Name(), "svg");
  EXPECT_STREQ(out->root->Attribute("xmlns"), "http://www.w3.org/2000/svg");
}

void collect(const tinyxml2::XMLElement* e, const char* name,
             std::vector<const tinyxml2::XMLElement*>* out) {
  for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c != nullptr;
       c = c->NextSiblingElement()) {
    if (std::string(c->Name()) == name) out->push_back(c);
    collect(c, name, out);
  }
}

std::vector<std::string> texts(const tinyxml2::XMLElement* root) {
  std::vector<const tinyxml2::XMLElement*> els;
  collect(root, "text", &els);
  std::vector<std::string> out;
  for (const auto* e : els) out.emplace_back(e->GetText() != nullptr ? e->GetText() : "");
  return out;
}

balance::BalanceProblem four_contacts(std::vector<std::string>* names) {
  balance::BalanceProblem p;
  p.mass_kg = 39;
  const Vector3d pos[4] = {{-0.1, -0.15, 0}, {0.1, -0.15, 0}, {0.1, 0.15, 0}, {-0.1, 0.15, 0}};
  for (int i = 0; i < 4; ++i) {
    balance::ContactPoint c;
    c.position_m = pos[i];
    EXPECT_TRUE(p.contacts.push_back(c));
    names->push_back(std::string("P").append(std::to_string(i)).append("<&>"));
  }
  return p;
}

TEST(SvgWriter, PolygonWithEqualAxisScalesAndLabels) {
  std::vector<std::string> names;
  const balance::BalanceProblem p = four_contacts(&names);
  auto region = std::make_unique<balance::Region>();
  region->status = balance::RegionStatus::kOk;
  region->dimension = 2;
  for (const balance::ContactPoint& c : p.contacts)
    ASSERT_TRUE(region->vertices.push_back(c.position_m));
  const std::string svg = balance::io::region_to_svg(*region, p, names, "Two feet & <friends>");
  SvgDoc d;
  parse_svg(svg, &d);
  if (HasFatalFailure()) return;
  const tinyxml2::XMLElement* title = d.root->FirstChildElement("title");
  ASSERT_NE(title, nullptr);
  EXPECT_STREQ(title->GetText(), "Two feet & <friends>");

  std::vector<const tinyxml2::XMLElement*> polygons;
  collect(d.root, "polygon", &polygons);
  ASSERT_EQ(polygons.size(), 1u);  // the region
  // Its corners: 2 distinct x and 2 distinct y pixel values, width / height = 0.2 / 0.3.
  std::set<double> xs, ys;
  std::string pts = polygons[0]->Attribute("points");
  for (char& ch : pts) {
    if (ch == ',') ch = ' ';
  }
  std::istringstream in(pts);
  double x = 0, y = 0;
  int count = 0;
  while (in >> x >> y) {
    xs.insert(x);
    ys.insert(y);
    ++count;
  }
  EXPECT_EQ(count, 4);
  ASSERT_EQ(xs.size(), 2u);
  ASSERT_EQ(ys.size(), 2u);
  const double w = *xs.rbegin() - *xs.begin(), h = *ys.rbegin() - *ys.begin();
  EXPECT_NEAR(w / h, 0.2 / 0.3, 1e-3);

  std::vector<const tinyxml2::XMLElement*> circles;
  collect(d.root, "circle", &circles);
  EXPECT_GE(circles.size(), 4u);  // the contacts (and the legend)
  const std::vector<std::string> t = texts(d.root);
  for (const std::string& n : names) {
    EXPECT_NE(std::find(t.begin(), t.end(), n), t.end()) << "label " << n;
  }
  EXPECT_NE(std::find(t.begin(), t.end(), "x (m)"), t.end());
  EXPECT_NE(std::find(t.begin(), t.end(), "y (m)"), t.end());
}

TEST(SvgWriter, CubeInThreeViewsDrawsEachEdgeOnce) {
  std::vector<std::string> names;
  const balance::BalanceProblem p = four_contacts(&names);
  auto region = std::make_unique<balance::Region>();
  region->status = balance::RegionStatus::kOk;
  region->dimension = 3;
  for (int m = 0; m < 8; ++m) {
    ASSERT_TRUE(region->vertices.push_back(
        Vector3d((m & 1) ? 0.05 : -0.05, (m & 2) ? 0.1 : -0.1, (m & 4) ? 1.0 : 0.5)));
  }
  // Six quadrilateral faces of the cube (index bits: 1 = x, 2 = y, 4 = z).
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  ASSERT_TRUE(region->face_start.push_back(0));
  for (const auto& f : faces) {
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(region->face_indices.push_back(f[k]));
    ASSERT_TRUE(region->face_start.push_back(region->face_indices.size()));
  }
  const std::string svg = balance::io::region_to_svg(*region, p, names, "cube");
  SvgDoc d;
  parse_svg(svg, &d);
  if (HasFatalFailure()) return;
  std::vector<const tinyxml2::XMLElement*> paths;
  collect(d.root, "path", &paths);
  int edge_paths = 0;
  for (const auto* e : paths) {
    const std::string dd = e->Attribute("d");
    if (dd.rfind("M", 0) != 0 || e->Attribute("stroke") == nullptr) continue;
    ++edge_paths;
    EXPECT_EQ(std::count(dd.begin(), dd.end(), 'M'), 12) << "a cube has 12 edges";
  }
  EXPECT_EQ(edge_paths, 3);  // one per view
  const std::vector<std::string> t = texts(d.root);
  for (const char* view : {"top view (x-y)", "front view (x-z)", "side view (y-z)"}) {
    EXPECT_NE(std::find(t.begin(), t.end(), view), t.end()) << view;
  }
  std::vector<const tinyxml2::XMLElement*> lines;
  collect(d.root, "line", &lines);
  int normals = 0;
  for (const auto* e : lines) normals += e->Attribute("marker-end") != nullptr;
  // Vertical normals are seen end-on in the top view: drawn in front and side views only
  // (4 + 4), plus the legend arrow.
  EXPECT_EQ(normals, 9);
}

TEST(SvgWriter, EmptyRegionStillDrawsTheContacts) {
  std::vector<std::string> names;
  const balance::BalanceProblem p = four_contacts(&names);
  auto region = std::make_unique<balance::Region>();
  region->status = balance::RegionStatus::kEmpty;
  region->dimension = 2;
  SvgDoc d;
  parse_svg(balance::io::region_to_svg(*region, p, names, "empty"), &d);
  if (HasFatalFailure()) return;
  const std::vector<std::string> t = texts(d.root);
  const std::string label = std::string("no region (") + to_string(region->status) + ")";
  EXPECT_NE(std::find(t.begin(), t.end(), label), t.end());
}

}  // namespace
