<?xml version="1.0" ?>
<!-- What the controller needs of HRP-4 beyond hrp4.urdf and hrp4.rsdf (models/README.md, "A robot
     folder"): sensor and sole frames of the URDF, the half-sitting posture (joints not listed
     at zero; hip + knee + ankle pitch = 0 keeps the soles parallel to the waist) and where the
     scenarios' scene is for this robot (world frame, the soles' midpoint at the origin). -->
<robot_config name="hrp4">
  <imu frame="IMU" />
  <soles right="R_SOLE" left="L_SOLE" />
  <force_sensors right_ankle="R_ANKLE_FT" left_ankle="L_ANKLE_FT" right_wrist="R_WRIST_FT"
                 left_wrist="L_WRIST_FT" />
  <!-- Knees bent, trunk slightly forward, arms relaxed away from the body. -->
  <half_sitting>
    <joint name="R_HIP_P" degrees="-22" />
    <joint name="R_KNEE_P" degrees="41" />
    <joint name="R_ANKLE_P" degrees="-19" />
    <joint name="L_HIP_P" degrees="-22" />
    <joint name="L_KNEE_P" degrees="41" />
    <joint name="L_ANKLE_P" degrees="-19" />
    <joint name="CHEST_P" degrees="8" />
    <joint name="R_SHOULDER_R" degrees="-10" />
    <joint name="L_SHOULDER_R" degrees="10" />
    <joint name="R_ELBOW_P" degrees="-30" />
    <joint name="L_ELBOW_P" degrees="-30" />
  </half_sitting>
  <!-- The paper's scene: a 70 cm table, the right palm target at (0.40, -0.30) on it, the box's
       near side 0.40 ahead, 0.30 left, its centre 0.85 high. -->
  <scene table_height_m="0.70" right_palm_x_m="0.40" right_palm_y_m="-0.30" box_side_x_m="0.40"
         box_y_m="0.30" box_z_m="0.85" />
  <!-- The root link (BODY, about 0.65 m high in half-sitting) below 0.45 m: fallen. -->
  <fall base_height_m="0.45" />
</robot_config>
