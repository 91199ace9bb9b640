<mujoco model="rh2">
  <compiler angle="radian"/>

  <option timestep="0.0002" integrator="implicitfast" cone="elliptic"/>

  <default>
    <default class="rh2">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1" mass="0"/>
      </default>
      <default class="sole">
        <geom type="box" conaffinity="0" group="3" priority="1" friction="1 0 0" solimp="0.99 0.99" rgba="0.1 0.1 0.1 0" mass="0"/>
      </default>
      <default class="frame">
        <site size="0.005 0 0" group="4"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="trunk" pos="0 0 0.88">
      <inertial pos="0 0 0.23628205128205132" mass="31.2" fullinertia="1.0525520512820514 0.8267120512820516 0.44343333333333323 0 0 0"/>
      <freejoint name="root"/>
      <geom name="trunk_visual0" class="visual" size="0.08 0.09 0.05" pos="0 0 0.05" type="box" rgba="0.8 0.45 0.2 1"/>
      <geom name="trunk_visual1" class="visual" size="0.11 0.19 0.2" pos="0 0 0.30000000000000004" type="box" rgba="0.8 0.45 0.2 1"/>
      <geom name="trunk_visual2" class="visual" size="0.045 0.045" pos="0 0.145 -0.005000000000000001" type="cylinder" rgba="0.25 0.27 0.3 1"/>
      <geom name="trunk_visual3" class="visual" size="0.045 0.045" pos="0 -0.145 -0.005000000000000001" type="cylinder" rgba="0.25 0.27 0.3 1"/>
      <site name="imu" class="frame"/>
      <body name="left_hip_yaw_link" pos="0 0.145 -0.05">
        <inertial pos="0 0 -0.04" mass="1.2" fullinertia="0.0011300000000000001 0.00164 0.0014900000000000002 0 0 0"/>
        <joint name="left_hip_yaw" range="-0.8 0.8" limited="true"/>
        <geom name="left_hip_yaw_link_visual0" class="visual" size="0.05 0.035 0.04" pos="0 0 -0.04" type="box" rgba="0.25 0.27 0.3 1"/>
        <body name="left_hip_roll_link" pos="0 0 -0.08">
          <inertial pos="0 0 0" mass="1.5" fullinertia="0.00245 0.0018750000000000004 0.00245 0 0 0"/>
          <joint name="left_hip_roll" range="-0.4 0.8" axis="1 0 0" limited="true"/>
          <geom name="left_hip_roll_link_visual0" class="visual" size="0.05 0.055" quat="0.7071067811865476 -0.7071067811865476 0 0" type="cylinder" rgba="0.25 0.27 0.3 1"/>
          <body name="left_thigh">
            <inertial pos="0 0 -0.165" mass="4.5" fullinertia="0.043115625 0.043115625 0.0045562499999999995 0 0 0"/>
            <joint name="left_hip_pitch" range="-1.6 0.6" axis="0 1 0" limited="true"/>
            <geom name="left_thigh_visual0" class="visual" size="0.045 0.165" pos="0 0 -0.165" type="cylinder" rgba="0.62 0.64 0.68 1"/>
            <body name="left_shank" pos="0 0 -0.33">
              <inertial pos="0 0 -0.15" mass="3.2" fullinertia="0.02528 0.02528 0.00256 0 0 0"/>
              <joint name="left_knee" range="0 2.2" axis="0 1 0" limited="true"/>
              <geom name="left_shank_visual0" class="visual" size="0.04 0.15" pos="0 0 -0.15" type="cylinder" rgba="0.62 0.64 0.68 1"/>
              <body name="left_ankle_link" pos="0 0 -0.3">
                <inertial pos="0 0 0" mass="0.5" fullinertia="0.0003 0.0003 0.0003 0 0 0"/>
                <joint name="left_ankle_pitch" range="-1 0.8" axis="0 1 0" limited="true"/>
                <geom name="left_ankle_link_visual0" class="visual" size="0.03 0.03 0.03" type="box" rgba="0.25 0.27 0.3 1"/>
                <body name="left_foot_link">
                  <inertial pos="0 0 -0.09800000000000002" mass="1.5" fullinertia="0.002234 0.005394 0.00604 0 0 0"/>
                  <joint name="left_ankle_roll" range="-0.5 0.5" axis="1 0 0" limited="true"/>
                  <geom name="left_foot_link_visual0" class="visual" size="0.035 0.03 0.034999999999999996" pos="0 0 -0.065" type="box" rgba="0.62 0.64 0.68 1"/>
                  <geom name="left_foot_link_visual1" class="visual" size="0.11 0.06 0.01" pos="0 0 -0.11" type="box" rgba="0.15 0.15 0.15 1"/>
                  <geom name="left_sole" class="sole" size="0.11 0.06 0.01" pos="0 0 -0.11" solref="-344.70457294707535 -37.13244257772846"/>
                  <site name="left_foot" class="frame" pos="0 0 -0.12"/>
                  <site name="left_sole" class="frame" pos="0 0 -0.12"/>
                  <site name="left_ankle" class="frame"/>
                </body>
                <body name="left_ankle_roll_rotor">
                  <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                  <joint name="left_ankle_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="6.52e-06" damping="2.5390625e-07" frictionloss="0.0203" axis="1 0 0"/>
                </body>
              </body>
              <body name="left_ankle_pitch_rotor" pos="0 0 -0.3">
                <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                <joint name="left_ankle_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="1.42e-05" damping="2.5390625e-07" frictionloss="0.0203" axis="0 1 0"/>
              </body>
            </body>
            <body name="left_knee_rotor" pos="0 0 -0.33">
              <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
              <joint name="left_knee_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="1.42e-05" damping="1.1284722222222222e-07" frictionloss="0.0203" axis="0 1 0"/>
            </body>
          </body>
          <body name="left_hip_pitch_rotor">
            <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
            <joint name="left_hip_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="6.52e-06" damping="2.5390625e-07" frictionloss="0.0203" axis="0 1 0"/>
          </body>
        </body>
        <body name="left_hip_roll_rotor" pos="0 0 -0.08">
          <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
          <joint name="left_hip_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="5.42e-05" damping="6.34765625e-08" frictionloss="0.0203" axis="1 0 0"/>
        </body>
      </body>
      <body name="right_hip_yaw_link" pos="0 -0.145 -0.05">
        <inertial pos="0 0 -0.04" mass="1.2" fullinertia="0.0011300000000000001 0.00164 0.0014900000000000002 0 0 0"/>
        <joint name="right_hip_yaw" range="-0.8 0.8" limited="true"/>
        <geom name="right_hip_yaw_link_visual0" class="visual" size="0.05 0.035 0.04" pos="0 0 -0.04" type="box" rgba="0.25 0.27 0.3 1"/>
        <body name="right_hip_roll_link" pos="0 0 -0.08">
          <inertial pos="0 0 0" mass="1.5" fullinertia="0.00245 0.0018750000000000004 0.00245 0 0 0"/>
          <joint name="right_hip_roll" range="-0.8 0.4" axis="1 0 0" limited="true"/>
          <geom name="right_hip_roll_link_visual0" class="visual" size="0.05 0.055" quat="0.7071067811865476 -0.7071067811865476 0 0" type="cylinder" rgba="0.25 0.27 0.3 1"/>
          <body name="right_thigh">
            <inertial pos="0 0 -0.165" mass="4.5" fullinertia="0.043115625 0.043115625 0.0045562499999999995 0 0 0"/>
            <joint name="right_hip_pitch" range="-1.6 0.6" axis="0 1 0" limited="true"/>
            <geom name="right_thigh_visual0" class="visual" size="0.045 0.165" pos="0 0 -0.165" type="cylinder" rgba="0.62 0.64 0.68 1"/>
            <body name="right_shank" pos="0 0 -0.33">
              <inertial pos="0 0 -0.15" mass="3.2" fullinertia="0.02528 0.02528 0.00256 0 0 0"/>
              <joint name="right_knee" range="0 2.2" axis="0 1 0" limited="true"/>
              <geom name="right_shank_visual0" class="visual" size="0.04 0.15" pos="0 0 -0.15" type="cylinder" rgba="0.62 0.64 0.68 1"/>
              <body name="right_ankle_link" pos="0 0 -0.3">
                <inertial pos="0 0 0" mass="0.5" fullinertia="0.0003 0.0003 0.0003 0 0 0"/>
                <joint name="right_ankle_pitch" range="-1 0.8" axis="0 1 0" limited="true"/>
                <geom name="right_ankle_link_visual0" class="visual" size="0.03 0.03 0.03" type="box" rgba="0.25 0.27 0.3 1"/>
                <body name="right_foot_link">
                  <inertial pos="0 0 -0.09800000000000002" mass="1.5" fullinertia="0.002234 0.005394 0.00604 0 0 0"/>
                  <joint name="right_ankle_roll" range="-0.5 0.5" axis="1 0 0" limited="true"/>
                  <geom name="right_foot_link_visual0" class="visual" size="0.035 0.03 0.034999999999999996" pos="0 0 -0.065" type="box" rgba="0.62 0.64 0.68 1"/>
                  <geom name="right_foot_link_visual1" class="visual" size="0.11 0.06 0.01" pos="0 0 -0.11" type="box" rgba="0.15 0.15 0.15 1"/>
                  <geom name="right_sole" class="sole" size="0.11 0.06 0.01" pos="0 0 -0.11" solref="-344.70457294707535 -37.13244257772846"/>
                  <site name="right_foot" class="frame" pos="0 0 -0.12"/>
                  <site name="right_sole" class="frame" pos="0 0 -0.12"/>
                  <site name="right_ankle" class="frame"/>
                </body>
                <body name="right_ankle_roll_rotor">
                  <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                  <joint name="right_ankle_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="6.52e-06" damping="2.5390625e-07" frictionloss="0.0203" axis="1 0 0"/>
                </body>
              </body>
              <body name="right_ankle_pitch_rotor" pos="0 0 -0.3">
                <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                <joint name="right_ankle_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="1.42e-05" damping="2.5390625e-07" frictionloss="0.0203" axis="0 1 0"/>
              </body>
            </body>
            <body name="right_knee_rotor" pos="0 0 -0.33">
              <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
              <joint name="right_knee_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="1.42e-05" damping="1.1284722222222222e-07" frictionloss="0.0203" axis="0 1 0"/>
            </body>
          </body>
          <body name="right_hip_pitch_rotor">
            <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
            <joint name="right_hip_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="6.52e-06" damping="2.5390625e-07" frictionloss="0.0203" axis="0 1 0"/>
          </body>
        </body>
        <body name="right_hip_roll_rotor" pos="0 0 -0.08">
          <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
          <joint name="right_hip_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="5.42e-05" damping="6.34765625e-08" frictionloss="0.0203" axis="1 0 0"/>
        </body>
      </body>
      <body name="left_hip_yaw_rotor" pos="0 0.145 -0.05">
        <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
        <joint name="left_hip_yaw_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="6.52e-06" damping="2.5390625e-07" frictionloss="0.0203"/>
      </body>
      <body name="right_hip_yaw_rotor" pos="0 -0.145 -0.05">
        <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
        <joint name="right_hip_yaw_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="6.52e-06" damping="2.5390625e-07" frictionloss="0.0203"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="left_hip_yaw_spring" stiffness="10000" springlength="0">
      <joint joint="left_hip_yaw_rotor" coef="0.00625"/>
      <joint joint="left_hip_yaw" coef="-1"/>
    </fixed>
    <fixed name="left_hip_roll_spring" stiffness="30000" springlength="0">
      <joint joint="left_hip_roll_rotor" coef="0.003125"/>
      <joint joint="left_hip_roll" coef="-1"/>
    </fixed>
    <fixed name="left_hip_pitch_spring" stiffness="20000" springlength="0">
      <joint joint="left_hip_pitch_rotor" coef="0.00625"/>
      <joint joint="left_hip_pitch" coef="-1"/>
    </fixed>
    <fixed name="left_knee_spring" stiffness="20000" springlength="0">
      <joint joint="left_knee_rotor" coef="0.004166666666666667"/>
      <joint joint="left_knee" coef="-1"/>
    </fixed>
    <fixed name="left_ankle_pitch_spring" stiffness="20000" springlength="0">
      <joint joint="left_ankle_pitch_rotor" coef="0.00625"/>
      <joint joint="left_ankle_pitch" coef="-1"/>
    </fixed>
    <fixed name="left_ankle_roll_spring" stiffness="20000" springlength="0">
      <joint joint="left_ankle_roll_rotor" coef="0.00625"/>
      <joint joint="left_ankle_roll" coef="-1"/>
    </fixed>
    <fixed name="right_hip_yaw_spring" stiffness="10000" springlength="0">
      <joint joint="right_hip_yaw_rotor" coef="0.00625"/>
      <joint joint="right_hip_yaw" coef="-1"/>
    </fixed>
    <fixed name="right_hip_roll_spring" stiffness="30000" springlength="0">
      <joint joint="right_hip_roll_rotor" coef="0.003125"/>
      <joint joint="right_hip_roll" coef="-1"/>
    </fixed>
    <fixed name="right_hip_pitch_spring" stiffness="20000" springlength="0">
      <joint joint="right_hip_pitch_rotor" coef="0.00625"/>
      <joint joint="right_hip_pitch" coef="-1"/>
    </fixed>
    <fixed name="right_knee_spring" stiffness="20000" springlength="0">
      <joint joint="right_knee_rotor" coef="0.004166666666666667"/>
      <joint joint="right_knee" coef="-1"/>
    </fixed>
    <fixed name="right_ankle_pitch_spring" stiffness="20000" springlength="0">
      <joint joint="right_ankle_pitch_rotor" coef="0.00625"/>
      <joint joint="right_ankle_pitch" coef="-1"/>
    </fixed>
    <fixed name="right_ankle_roll_spring" stiffness="20000" springlength="0">
      <joint joint="right_ankle_roll_rotor" coef="0.00625"/>
      <joint joint="right_ankle_roll" coef="-1"/>
    </fixed>
  </tendon>

  <actuator>
    <dcmotor name="left_hip_yaw_motor" joint="left_hip_yaw_rotor" nsample="20" delay="0.004" motorconst="0.0758" resistance="4.75" saturation="0.5" inductance="0 0.00027157894736842104" controller="0.41183885244865676 10.350639306524407 0.004486917877277504 0 0.07400305668902935 48" input="pos vel ff"/>
    <dcmotor name="left_hip_roll_motor" joint="left_hip_roll_rotor" nsample="20" delay="0.004" motorconst="0.0775" resistance="0.836" saturation="0.8125" inductance="0 0.00037918660287081344" controller="3.423568374649877 86.04365803889921 0.03442840106130868 0 0.0517151509706684 48" input="pos vel ff"/>
    <dcmotor name="left_hip_pitch_motor" joint="left_hip_pitch_rotor" nsample="20" delay="0.004" motorconst="0.0758" resistance="4.75" saturation="0.6064" inductance="0 0.00027157894736842104" controller="0.41183885244865676 10.350639306524407 0.004486917877277504 0 0.07400305668902935 48" input="pos vel ff"/>
    <dcmotor name="left_knee_motor" joint="left_knee_rotor" nsample="20" delay="0.004" motorconst="0.0603" resistance="1.16" saturation="0.5" inductance="0 0.00028448275862068967" controller="0.8969496479710009 22.542803397645176 0.010272258853783595 0 0.11068598566821328 48" input="pos vel ff"/>
    <dcmotor name="left_ankle_pitch_motor" joint="left_ankle_pitch_rotor" nsample="20" delay="0.004" motorconst="0.0603" resistance="1.16" saturation="0.603" inductance="0 0.00028448275862068967" controller="0.8969496479710009 22.542803397645176 0.010272258853783595 0 0.11068598566821328 48" input="pos vel ff"/>
    <dcmotor name="left_ankle_roll_motor" joint="left_ankle_roll_rotor" nsample="20" delay="0.004" motorconst="0.0758" resistance="4.75" saturation="0.5" inductance="0 0.00027157894736842104" controller="0.41183885244865676 10.350639306524407 0.004486917877277504 0 0.07400305668902935 48" input="pos vel ff"/>
    <dcmotor name="right_hip_yaw_motor" joint="right_hip_yaw_rotor" nsample="20" delay="0.004" motorconst="0.0758" resistance="4.75" saturation="0.5" inductance="0 0.00027157894736842104" controller="0.41183885244865676 10.350639306524407 0.004486917877277504 0 0.07400305668902935 48" input="pos vel ff"/>
    <dcmotor name="right_hip_roll_motor" joint="right_hip_roll_rotor" nsample="20" delay="0.004" motorconst="0.0775" resistance="0.836" saturation="0.8125" inductance="0 0.00037918660287081344" controller="3.423568374649877 86.04365803889921 0.03442840106130868 0 0.0517151509706684 48" input="pos vel ff"/>
    <dcmotor name="right_hip_pitch_motor" joint="right_hip_pitch_rotor" nsample="20" delay="0.004" motorconst="0.0758" resistance="4.75" saturation="0.6064" inductance="0 0.00027157894736842104" controller="0.41183885244865676 10.350639306524407 0.004486917877277504 0 0.07400305668902935 48" input="pos vel ff"/>
    <dcmotor name="right_knee_motor" joint="right_knee_rotor" nsample="20" delay="0.004" motorconst="0.0603" resistance="1.16" saturation="0.5" inductance="0 0.00028448275862068967" controller="0.8969496479710009 22.542803397645176 0.010272258853783595 0 0.11068598566821328 48" input="pos vel ff"/>
    <dcmotor name="right_ankle_pitch_motor" joint="right_ankle_pitch_rotor" nsample="20" delay="0.004" motorconst="0.0603" resistance="1.16" saturation="0.603" inductance="0 0.00028448275862068967" controller="0.8969496479710009 22.542803397645176 0.010272258853783595 0 0.11068598566821328 48" input="pos vel ff"/>
    <dcmotor name="right_ankle_roll_motor" joint="right_ankle_roll_rotor" nsample="20" delay="0.004" motorconst="0.0758" resistance="4.75" saturation="0.5" inductance="0 0.00027157894736842104" controller="0.41183885244865676 10.350639306524407 0.004486917877277504 0 0.07400305668902935 48" input="pos vel ff"/>
  </actuator>

  <sensor>
    <jointpos joint="left_hip_yaw" name="left_hip_yaw_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="left_hip_yaw_rotor" name="left_hip_yaw_motor_pos"/>
    <jointpos joint="left_hip_roll" name="left_hip_roll_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="left_hip_roll_rotor" name="left_hip_roll_motor_pos"/>
    <jointpos joint="left_hip_pitch" name="left_hip_pitch_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="left_hip_pitch_rotor" name="left_hip_pitch_motor_pos"/>
    <jointpos joint="left_knee" name="left_knee_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="left_knee_rotor" name="left_knee_motor_pos"/>
    <jointpos joint="left_ankle_pitch" name="left_ankle_pitch_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="left_ankle_pitch_rotor" name="left_ankle_pitch_motor_pos"/>
    <jointpos joint="left_ankle_roll" name="left_ankle_roll_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="left_ankle_roll_rotor" name="left_ankle_roll_motor_pos"/>
    <jointpos joint="right_hip_yaw" name="right_hip_yaw_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="right_hip_yaw_rotor" name="right_hip_yaw_motor_pos"/>
    <jointpos joint="right_hip_roll" name="right_hip_roll_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="right_hip_roll_rotor" name="right_hip_roll_motor_pos"/>
    <jointpos joint="right_hip_pitch" name="right_hip_pitch_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="right_hip_pitch_rotor" name="right_hip_pitch_motor_pos"/>
    <jointpos joint="right_knee" name="right_knee_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="right_knee_rotor" name="right_knee_motor_pos"/>
    <jointpos joint="right_ankle_pitch" name="right_ankle_pitch_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="right_ankle_pitch_rotor" name="right_ankle_pitch_motor_pos"/>
    <jointpos joint="right_ankle_roll" name="right_ankle_roll_link_pos" nsample="9" delay="0.0018000000000000002"/>
    <jointpos joint="right_ankle_roll_rotor" name="right_ankle_roll_motor_pos"/>
    <framequat objtype="site" objname="imu" name="imu_orientation" nsample="9" delay="0.0018000000000000002"/>
    <gyro site="imu" name="imu_gyro" nsample="9" delay="0.0018000000000000002"/>
    <accelerometer site="imu" name="imu_accelerometer" nsample="9" delay="0.0018000000000000002"/>
    <force site="left_ankle" name="left_ankle_force" nsample="9" delay="0.0018000000000000002"/>
    <torque site="left_ankle" name="left_ankle_torque" nsample="9" delay="0.0018000000000000002"/>
    <force site="right_ankle" name="right_ankle_force" nsample="9" delay="0.0018000000000000002"/>
    <torque site="right_ankle" name="right_ankle_torque" nsample="9" delay="0.0018000000000000002"/>
  </sensor>

  <keyframe>
    <key name="stand" qpos="-0.03554864223556436 2.383248611714745e-19 0.7227474330700808 1 3.105617485310765e-25 4.372123134720366e-21 -1.2904609316373593e-25 2.580979212778299e-25 -3.4359070705442316e-17 -0.7514691752811931 1.4362313657349273 -0.6847621904537342 3.435907008434886e-17 0 0 0 0 0 2.5809107699483317e-25 3.068588527700975e-17 -0.751469175281193 1.4362313657349268 -0.6847621904537341 -3.0685885898133586e-17 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
