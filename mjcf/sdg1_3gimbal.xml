<mujoco model="tdfg_sdg1_3gimbal">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="1e-05" integrator="RK4">
    <flag contact="disable" energy="enable"/>
  </option>

  <statistic extent="0.06" center="0 0 0"/>

  <worldbody>
    <body name="platform">
      <inertial pos="0 0 0" mass="0.5" diaginertia="0.0005 0.0005 0.0005"/>
      <geom size="0.04 0.04 0.003" pos="0 0 -0.033" type="box" contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.3 1" mass="0"/>
      <body name="case">
        <inertial pos="0 0 0" mass="0.1" diaginertia="5e-05 5e-05 5e-05"/>
        <geom name="case_shell" size="0.026 0.03" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 0.25" mass="0"/>
        <site name="case_origin" size="0.001"/>
        <body name="shaft">
          <inertial pos="0 0 0" mass="0.01" diaginertia="2e-06 2e-06 2e-06"/>
          <joint name="spin"/>
          <geom size="0.0015 0.012" pos="0 0 -0.014" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1" mass="0"/>
          <body name="gimbal0">
            <inertial pos="0 0 0" mass="0.008" diaginertia="2.8e-07 2.8e-07 5.12e-07"/>
            <joint name="gimbal0_inner" stiffness="0.00946522" axis="1 0 0"/>
            <geom size="0.0006 0.008" quat="0.707107 0 0.707107 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.8 1" mass="0"/>
            <geom size="0.0006 0.0072" quat="0.707107 0.707107 0 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.8 1" mass="0"/>
            <body name="rotor">
              <inertial pos="0 0 0" mass="0.0833333" diaginertia="2.34667e-05 2.34667e-05 4.692e-05"/>
              <joint name="gimbal0_outer" stiffness="0.00946522" axis="0 1 0"/>
              <geom name="rotor_disc" size="0.018 0.004" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_mark" size="0.0171 0.0015 0.0042" type="box" contype="0" conaffinity="0" group="1" rgba="0.3 0.2 0.1 1" mass="0"/>
              <site name="rotor_origin" size="0.001"/>
            </body>
          </body>
          <body name="gimbal1" quat="0.866025 0 0 0.5">
            <inertial pos="0 0 0" mass="0.008" diaginertia="2.8e-07 2.8e-07 5.12e-07"/>
            <joint name="gimbal1_inner" stiffness="0.00946522" axis="1 0 0"/>
            <geom size="0.0006 0.008" quat="0.707107 0 0.707107 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.8 1" mass="0"/>
            <geom size="0.0006 0.0072" quat="0.707107 0.707107 0 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.8 1" mass="0"/>
            <body name="rotor_seg1" quat="0.866025 0 0 -0.5">
              <inertial pos="0 0 0" mass="0.0833333" diaginertia="2.34667e-05 2.34667e-05 4.692e-05"/>
              <joint name="gimbal1_outer" stiffness="0.00946522" axis="-0.866025 0.5 0"/>
              <joint name="rotor_seg1_twist"/>
            </body>
          </body>
          <body name="gimbal2" quat="0.5 0 0 0.866025">
            <inertial pos="0 0 0" mass="0.008" diaginertia="2.8e-07 2.8e-07 5.12e-07"/>
            <joint name="gimbal2_inner" stiffness="0.00946522" axis="1 0 0"/>
            <geom size="0.0006 0.008" quat="0.707107 0 0.707107 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.8 1" mass="0"/>
            <geom size="0.0006 0.0072" quat="0.707107 0.707107 0 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.8 1" mass="0"/>
            <body name="rotor_seg2" quat="0.5 0 0 -0.866025">
              <inertial pos="0 0 0" mass="0.0833333" diaginertia="2.34667e-05 2.34667e-05 4.692e-05"/>
              <joint name="gimbal2_outer" stiffness="0.00946522" axis="-0.866025 -0.5 0"/>
              <joint name="rotor_seg2_twist"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <equality>
    <weld name="rotor_weld1" body1="rotor" body2="rotor_seg1" relpose="0 0 0 1 0 0 0" solref="2e-05" solimp="0.95"/>
    <weld name="rotor_weld2" body1="rotor" body2="rotor_seg2" relpose="0 0 0 1 0 0 0" solref="2e-05" solimp="0.95"/>
  </equality>

  <actuator>
    <general name="spin_motor" joint="spin" input="vel" biastype="affine" gainprm="0.00906639" biasprm="0 0 -0.00906639"/>
    <general name="torquer_x" site="rotor_origin" refsite="case_origin" gear="0 0 0 1"/>
    <general name="torquer_y" site="rotor_origin" refsite="case_origin" gear="0 0 0 0 1"/>
  </actuator>

  <sensor>
    <gyro site="case_origin" name="case_gyro"/>
    <accelerometer site="case_origin" name="case_accel"/>
  </sensor>
</mujoco>
