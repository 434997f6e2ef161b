<?xml version="1.0" ?>
<!-- What the controller needs of JVRC-1 beyond jvrc1.urdf and jvrc1.rsdf (models/README.md, "A
     robot folder"). The sensor frames are upstream's: the IMU (gsensor) on the pelvis, the
     6-axis force sensors at the ankle and wrist joints (rfsensor, lfsensor, rhsensor, lhsensor);
     the sole frames are added to the URDF here (README.md). -->
<robot_config name="jvrc1">
  <imu frame="gsensor" />
  <soles right="R_SOLE" left="L_SOLE" />
  <force_sensors right_ankle="rfsensor" left_ankle="lfsensor" right_wrist="rhsensor"
                 left_wrist="lhsensor" />
  <!-- Ours (not mc_rtc's deeper one): knees bent 50 deg, hip + knee + ankle pitch = 0 so the soles
       stay parallel to the waist, arms relaxed away from the body. -->
  <half_sitting>
    <joint name="R_HIP_P" degrees="-25" />
    <joint name="R_KNEE" degrees="50" />
    <joint name="R_ANKLE_P" degrees="-25" />
    <joint name="L_HIP_P" degrees="-25" />
    <joint name="L_KNEE" degrees="50" />
    <joint name="L_ANKLE_P" degrees="-25" />
    <joint name="R_SHOULDER_R" degrees="-10" />
    <joint name="L_SHOULDER_R" degrees="10" />
    <joint name="R_ELBOW_P" degrees="-30" />
    <joint name="L_ELBOW_P" degrees="-30" />
  </half_sitting>
  <!-- JVRC-1's shoulders are about 1.3 m high and its arm (shoulder to palm) about 0.6 m long:
       the paper's 70 cm table at 40 cm is out of reach; the table is 85 cm high and the palm
       target 35 cm ahead; the box's centre is on that table (0.85 + 0.15 m). Its palms' approaches
       end 5 cm off the table and the box (8 cm, the scenario files', is beyond its reach). -->
  <scene table_height_m="0.85" right_palm_x_m="0.35" right_palm_y_m="-0.30" box_side_x_m="0.40"
         box_y_m="0.30" box_z_m="1.00" palm_approach_offset_m="0.05" />
  <!-- The root link (the pelvis, about 0.79 m high in half-sitting) below 0.55 m: fallen (the
       same 70 % of the standing height as HRP-4's). -->
  <fall base_height_m="0.55" />
</robot_config>
