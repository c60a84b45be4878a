<mujoco model="tdfg_sdg1_1gimbal">
  <compiler angle="radian" inertiafromgeom="false"/>

  <option timestep="2e-05" tolerance="1e-12" integrator="RK4">
    <flag contact="disable" energy="enable"/>
  </option>

  <statistic extent="0.06" center="0 0 0"/>

  <worldbody>
    <body name="platform">
      <inertial pos="0 0 0" mass="0.5" diaginertia="0.0005 0.0005 0.0005"/>
      <geom size="0.04 0.04 0.003" pos="0 0 -0.033" type="box" contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.3 0.25" mass="0"/>
      <body name="case">
        <inertial pos="0 0 0" mass="0.1" diaginertia="5e-05 5e-05 5e-05"/>
        <geom name="case_shell" size="0.026 0.03" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.6 0.6 0.65 0.25" mass="0"/>
        <site name="case_origin" size="0.001"/>
        <body name="shaft">
          <inertial pos="0 0 0" mass="0.01" diaginertia="2e-06 2e-06 2e-06"/>
          <joint name="spin"/>
          <geom name="shaft_rod" size="0.0015 0.014" pos="0 0 -0.012" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1" mass="0"/>
          <geom name="zero_tilt_ref0" size="0.0002 0.00274105" pos="0.0206422 0.0027176 0" quat="0.707107 -0.701057 -0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref1" size="0.0002 0.00274105" pos="0.0192355 0.0079676 0" quat="0.707107 -0.653281 -0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref2" size="0.0002 0.00274105" pos="0.0165179 0.0126746 0" quat="0.707107 -0.560986 -0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref3" size="0.0002 0.00274105" pos="0.0126746 0.0165179 0" quat="0.707107 -0.430459 -0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref4" size="0.0002 0.00274105" pos="0.0079676 0.0192355 0" quat="0.707107 -0.270598 -0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref5" size="0.0002 0.00274105" pos="0.0027176 0.0206422 0" quat="0.707107 -0.092296 -0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref6" size="0.0002 0.00274105" pos="-0.0027176 0.0206422 0" quat="0.707107 0.092296 -0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref7" size="0.0002 0.00274105" pos="-0.0079676 0.0192355 0" quat="0.707107 0.270598 -0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref8" size="0.0002 0.00274105" pos="-0.0126746 0.0165179 0" quat="0.707107 0.430459 -0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref9" size="0.0002 0.00274105" pos="-0.0165179 0.0126746 0" quat="0.707107 0.560986 -0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref10" size="0.0002 0.00274105" pos="-0.0192355 0.0079676 0" quat="0.707107 0.653281 -0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref11" size="0.0002 0.00274105" pos="-0.0206422 0.0027176 0" quat="0.707107 0.701057 -0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref12" size="0.0002 0.00274105" pos="-0.0206422 -0.0027176 0" quat="0.707107 0.701057 0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref13" size="0.0002 0.00274105" pos="-0.0192355 -0.0079676 0" quat="0.707107 0.653281 0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref14" size="0.0002 0.00274105" pos="-0.0165179 -0.0126746 0" quat="0.707107 0.560986 0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref15" size="0.0002 0.00274105" pos="-0.0126746 -0.0165179 0" quat="0.707107 0.430459 0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref16" size="0.0002 0.00274105" pos="-0.0079676 -0.0192355 0" quat="0.707107 0.270598 0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref17" size="0.0002 0.00274105" pos="-0.0027176 -0.0206422 0" quat="0.707107 0.092296 0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref18" size="0.0002 0.00274105" pos="0.0027176 -0.0206422 0" quat="0.707107 -0.092296 0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref19" size="0.0002 0.00274105" pos="0.0079676 -0.0192355 0" quat="0.707107 -0.270598 0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref20" size="0.0002 0.00274105" pos="0.0126746 -0.0165179 0" quat="0.707107 -0.430459 0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref21" size="0.0002 0.00274105" pos="0.0165179 -0.0126746 0" quat="0.707107 -0.560986 0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref22" size="0.0002 0.00274105" pos="0.0192355 -0.0079676 0" quat="0.707107 -0.653281 0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="zero_tilt_ref23" size="0.0002 0.00274105" pos="0.0206422 -0.0027176 0" quat="0.707107 -0.701057 0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.8 0.8 0.8 1" mass="0"/>
          <geom name="shaft_hub_arm0" size="0.0005 0.0078" quat="0.707107 0 0.707107 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.75 1" mass="0"/>
          <body name="gimbal0">
            <inertial pos="0 0 0" mass="0.008" diaginertia="2.8e-07 2.8e-07 5.12e-07"/>
            <joint name="gimbal0_inner" stiffness="0.00946522" axis="1 0 0"/>
            <geom name="gimbal0_ring0" size="0.0006 0.00175581" pos="0.00865746 0.00172208 0" quat="0.707107 -0.69352 -0.13795 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring1" size="0.0006 0.00175581" pos="0.00733944 0.00490406 0" quat="0.707107 -0.587938 -0.392847 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring2" size="0.0006 0.00175581" pos="0.00490406 0.00733944 0" quat="0.707107 -0.392847 -0.587938 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring3" size="0.0006 0.00175581" pos="0.00172208 0.00865746 0" quat="0.707107 -0.13795 -0.69352 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring4" size="0.0006 0.00175581" pos="-0.00172208 0.00865746 0" quat="0.707107 0.13795 -0.69352 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring5" size="0.0006 0.00175581" pos="-0.00490406 0.00733944 0" quat="0.707107 0.392847 -0.587938 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring6" size="0.0006 0.00175581" pos="-0.00733944 0.00490406 0" quat="0.707107 0.587938 -0.392847 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring7" size="0.0006 0.00175581" pos="-0.00865746 0.00172208 0" quat="0.707107 0.69352 -0.13795 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring8" size="0.0006 0.00175581" pos="-0.00865746 -0.00172208 0" quat="0.707107 0.69352 0.13795 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring9" size="0.0006 0.00175581" pos="-0.00733944 -0.00490406 0" quat="0.707107 0.587938 0.392847 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring10" size="0.0006 0.00175581" pos="-0.00490406 -0.00733944 0" quat="0.707107 0.392847 0.587938 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring11" size="0.0006 0.00175581" pos="-0.00172208 -0.00865746 0" quat="0.707107 0.13795 0.69352 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring12" size="0.0006 0.00175581" pos="0.00172208 -0.00865746 0" quat="0.707107 -0.13795 0.69352 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring13" size="0.0006 0.00175581" pos="0.00490406 -0.00733944 0" quat="0.707107 -0.392847 0.587938 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring14" size="0.0006 0.00175581" pos="0.00733944 -0.00490406 0" quat="0.707107 -0.587938 0.392847 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_ring15" size="0.0006 0.00175581" pos="0.00865746 -0.00172208 0" quat="0.707107 -0.69352 0.13795 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.2 0.4 0.85 1" mass="0"/>
            <geom name="gimbal0_inner_flexure_a" size="0.0012 0.0008 0.0012" pos="0.009 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.85 0.15 0.15 1" mass="0"/>
            <geom name="gimbal0_outer_flexure_a" size="0.0008 0.0012 0.0012" pos="0 0.009 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.95 0.55 0.1 1" mass="0"/>
            <geom name="gimbal0_inner_flexure_b" size="0.0012 0.0008 0.0012" pos="-0.009 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.85 0.15 0.15 1" mass="0"/>
            <geom name="gimbal0_outer_flexure_b" size="0.0008 0.0012 0.0012" pos="0 -0.009 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.95 0.55 0.1 1" mass="0"/>
            <body name="rotor">
              <inertial pos="0 0 0" mass="0.25" diaginertia="7.04e-05 7.04e-05 0.00014076"/>
              <joint name="gimbal0_outer" stiffness="0.00946522" axis="0 1 0"/>
              <geom name="rotor_arm0_a" size="0.0006 0.0039" pos="0 0.0141 0" quat="0.707107 -0.707107 0 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_arm0_b" size="0.0006 0.0039" pos="0 -0.0141 0" quat="0.707107 0.707107 0 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim0" size="0.0016 0.00234947" pos="0.0176933 0.00232937 0" quat="0.707107 -0.701057 -0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim1" size="0.0016 0.00234947" pos="0.0164876 0.00682937 0" quat="0.707107 -0.653281 -0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim2" size="0.0016 0.00234947" pos="0.0141582 0.010864 0" quat="0.707107 -0.560986 -0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim3" size="0.0016 0.00234947" pos="0.010864 0.0141582 0" quat="0.707107 -0.430459 -0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim4" size="0.0016 0.00234947" pos="0.00682937 0.0164876 0" quat="0.707107 -0.270598 -0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim5" size="0.0016 0.00234947" pos="0.00232937 0.0176933 0" quat="0.707107 -0.092296 -0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim6" size="0.0016 0.00234947" pos="-0.00232937 0.0176933 0" quat="0.707107 0.092296 -0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim7" size="0.0016 0.00234947" pos="-0.00682937 0.0164876 0" quat="0.707107 0.270598 -0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim8" size="0.0016 0.00234947" pos="-0.010864 0.0141582 0" quat="0.707107 0.430459 -0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim9" size="0.0016 0.00234947" pos="-0.0141582 0.010864 0" quat="0.707107 0.560986 -0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim10" size="0.0016 0.00234947" pos="-0.0164876 0.00682937 0" quat="0.707107 0.653281 -0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim11" size="0.0016 0.00234947" pos="-0.0176933 0.00232937 0" quat="0.707107 0.701057 -0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim12" size="0.0016 0.00234947" pos="-0.0176933 -0.00232937 0" quat="0.707107 0.701057 0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim13" size="0.0016 0.00234947" pos="-0.0164876 -0.00682937 0" quat="0.707107 0.653281 0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim14" size="0.0016 0.00234947" pos="-0.0141582 -0.010864 0" quat="0.707107 0.560986 0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim15" size="0.0016 0.00234947" pos="-0.010864 -0.0141582 0" quat="0.707107 0.430459 0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim16" size="0.0016 0.00234947" pos="-0.00682937 -0.0164876 0" quat="0.707107 0.270598 0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim17" size="0.0016 0.00234947" pos="-0.00232937 -0.0176933 0" quat="0.707107 0.092296 0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim18" size="0.0016 0.00234947" pos="0.00232937 -0.0176933 0" quat="0.707107 -0.092296 0.701057 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim19" size="0.0016 0.00234947" pos="0.00682937 -0.0164876 0" quat="0.707107 -0.270598 0.653281 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim20" size="0.0016 0.00234947" pos="0.010864 -0.0141582 0" quat="0.707107 -0.430459 0.560986 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim21" size="0.0016 0.00234947" pos="0.0141582 -0.010864 0" quat="0.707107 -0.560986 0.430459 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim22" size="0.0016 0.00234947" pos="0.0164876 -0.00682937 0" quat="0.707107 -0.653281 0.270598 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_rim23" size="0.0016 0.00234947" pos="0.0176933 -0.00232937 0" quat="0.707107 -0.701057 0.092296 0" type="capsule" contype="0" conaffinity="0" group="1" rgba="0.85 0.65 0.2 1" mass="0"/>
              <geom name="rotor_mark" size="0.0025 0.0012 0.0025" pos="0.018 0 0" type="box" contype="0" conaffinity="0" group="1" rgba="0.3 0.2 0.1 1" mass="0"/>
              <site name="rotor_origin" size="0.001"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="spin_motor" joint="spin" input="vel" biastype="affine" gainprm="0.00900205" biasprm="0 0 -0.00900205"/>
    <general name="torquer_x" site="rotor_origin" refsite="case_origin" gear="0 0 0 1"/>
    <general name="torquer_y" site="rotor_origin" refsite="case_origin" gear="0 0 0 0 1"/>
  </actuator>

  <sensor>
    <gyro site="case_origin" name="case_gyro"/>
    <accelerometer site="case_origin" name="case_accel"/>
  </sensor>
</mujoco>
