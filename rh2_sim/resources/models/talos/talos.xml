<mujoco model="talos">
  <compiler angle="radian"/>

  <option timestep="0.0002" integrator="implicitfast" cone="elliptic"/>

  <default>
    <default class="talos">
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
    <body name="trunk" pos="0 0 1.08305">
      <inertial pos="-0.028395009000642422 0.0020677165754946158 0.10260081672961772" mass="55.12283199999999" fullinertia="4.842166733633729 2.4465090172648005 2.9350424605918017 0.0019844603238086925 0.13458740656953172 0.01504927717952366"/>
      <freejoint name="root"/>
      <site name="imu" class="frame"/>
      <body name="leg_left_1_link" pos="-0.02 0.085 -0.27105">
        <inertial pos="0.0232 -9e-05 0.04949" mass="1.88569" fullinertia="0.003848 0.005994 0.003222 3.2e-05 -0.000826 7.8e-05"/>
        <joint name="left_hip_yaw" range="-0.349065850399 1.57079632679" limited="true"/>
        <body name="leg_left_2_link">
          <inertial pos="0.01583 -0.00021 0.00619" mass="2.37607" fullinertia="0.003421 0.004024 0.004164 -0.000113 -0.000225 -3.1e-05"/>
          <joint name="left_hip_roll" range="-0.5236 0.5236" axis="1 0 0" limited="true"/>
          <body name="leg_left_3_link">
            <inertial pos="0.00658 0.06563 -0.17278" mass="6.82734" fullinertia="0.123906 0.108447 0.027812 -0.000412 -0.002059 0.016725"/>
            <joint name="left_hip_pitch" range="-2.095 0.7" axis="0 1 0" limited="true"/>
            <body name="leg_left_4_link" pos="0 0 -0.38">
              <inertial pos="0.015199999999999997 0.023309999999999994 -0.12062999999999997" mass="3.63668" fullinertia="0.035315 0.029336 0.01174 2.9e-05 -0.000166 -0.001305"/>
              <joint name="left_knee" range="0 2.618" axis="0 1 0" limited="true"/>
              <body name="leg_left_5_link" pos="0 0 -0.325">
                <inertial pos="-0.01106 0.04708 0.05271" mass="1.24433" fullinertia="0.011487 0.009526 0.003908 -0.000686 -0.000526 0.002633"/>
                <joint name="left_ankle_pitch" range="-1.309 0.768" axis="0 1 0" limited="true"/>
                <body name="leg_left_6_link">
                  <inertial pos="-0.020739934001009618 -0.0001888158821366472 -0.060879236368622115" mass="1.60457" fullinertia="0.003959405005151498 0.006697733070627333 0.005148328782976187 1.5960594125398083e-05 -0.0010313745966301314 -1.6912370549100383e-05"/>
                  <joint name="left_ankle_roll" range="-0.5236 0.5236" axis="1 0 0" limited="true"/>
                  <geom name="left_sole" class="sole" size="0.1025 0.061 0.005" pos="0 0 -0.102" solref="-405.9643038164013 -40.29711174843186"/>
                  <site name="left_foot" class="frame" pos="0 0 -0.107"/>
                  <site name="left_sole" class="frame" pos="0 0 -0.107"/>
                  <site name="left_ankle" class="frame"/>
                </body>
                <body name="left_ankle_roll_rotor">
                  <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                  <joint name="left_ankle_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="3e-05" damping="2.5390625e-07" frictionloss="0.0203" axis="1 0 0"/>
                </body>
              </body>
              <body name="left_ankle_pitch_rotor" pos="0 0 -0.325">
                <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                <joint name="left_ankle_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0001" damping="6.499999999999999e-07" frictionloss="0.0203" axis="0 1 0"/>
              </body>
            </body>
            <body name="left_knee_rotor" pos="0 0 -0.38">
              <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
              <joint name="left_knee_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0002" damping="6.499999999999999e-07" frictionloss="0.0203" axis="0 1 0"/>
            </body>
          </body>
          <body name="left_hip_pitch_rotor">
            <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
            <joint name="left_hip_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0001" damping="6.499999999999999e-07" frictionloss="0.0203" axis="0 1 0"/>
          </body>
        </body>
        <body name="left_hip_roll_rotor">
          <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
          <joint name="left_hip_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0001" damping="6.499999999999999e-07" frictionloss="0.0203" axis="1 0 0"/>
        </body>
      </body>
      <body name="leg_right_1_link" pos="-0.02 -0.085 -0.27105">
        <inertial pos="0.0232 -9e-05 0.04949" mass="1.88569" fullinertia="0.003848 0.005994 0.003222 3.2e-05 -0.000826 7.8e-05"/>
        <joint name="right_hip_yaw" range="-1.57079632679 0.349065850399" limited="true"/>
        <body name="leg_right_2_link">
          <inertial pos="0.01583 -0.00021 0.00619" mass="2.37607" fullinertia="0.003421 0.004024 0.004164 -0.000113 -0.000225 -3.1e-05"/>
          <joint name="right_hip_roll" range="-0.5236 0.5236" axis="1 0 0" limited="true"/>
          <body name="leg_right_3_link">
            <inertial pos="0.00658 -0.06563 -0.17278" mass="6.82734" fullinertia="0.123906 0.108447 0.027812 0.000412 -0.002059 -0.016725"/>
            <joint name="right_hip_pitch" range="-2.095 0.7" axis="0 1 0" limited="true"/>
            <body name="leg_right_4_link" pos="0 0 -0.38">
              <inertial pos="0.015199999999999997 -0.023309999999999994 -0.12062999999999997" mass="3.63668" fullinertia="0.035315 0.029336 0.01174 -2.9e-05 -0.000166 0.001305"/>
              <joint name="right_knee" range="0 2.618" axis="0 1 0" limited="true"/>
              <body name="leg_right_5_link" pos="0 0 -0.325">
                <inertial pos="-0.01106 -0.04708 0.05271" mass="1.24433" fullinertia="0.011487 0.009526 0.003908 0.000686 -0.000526 -0.002633"/>
                <joint name="right_ankle_pitch" range="-1.309 0.768" axis="0 1 0" limited="true"/>
                <body name="leg_right_6_link">
                  <inertial pos="-0.020739934001009618 -0.0001888158821366472 -0.060879236368622115" mass="1.60457" fullinertia="0.003959405005151498 0.006697733070627333 0.005148328782976187 1.5960594125398083e-05 -0.0010313745966301314 -1.6912370549100383e-05"/>
                  <joint name="right_ankle_roll" range="-0.5236 0.5236" axis="1 0 0" limited="true"/>
                  <geom name="right_sole" class="sole" size="0.1025 0.061 0.005" pos="0 0 -0.102" solref="-406.0010767820431 -40.29893679897985"/>
                  <site name="right_foot" class="frame" pos="0 0 -0.107"/>
                  <site name="right_sole" class="frame" pos="0 0 -0.107"/>
                  <site name="right_ankle" class="frame"/>
                </body>
                <body name="right_ankle_roll_rotor">
                  <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                  <joint name="right_ankle_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="3e-05" damping="2.5390625e-07" frictionloss="0.0203" axis="1 0 0"/>
                </body>
              </body>
              <body name="right_ankle_pitch_rotor" pos="0 0 -0.325">
                <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
                <joint name="right_ankle_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0001" damping="6.499999999999999e-07" frictionloss="0.0203" axis="0 1 0"/>
              </body>
            </body>
            <body name="right_knee_rotor" pos="0 0 -0.38">
              <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
              <joint name="right_knee_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0002" damping="6.499999999999999e-07" frictionloss="0.0203" axis="0 1 0"/>
            </body>
          </body>
          <body name="right_hip_pitch_rotor">
            <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
            <joint name="right_hip_pitch_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0001" damping="6.499999999999999e-07" frictionloss="0.0203" axis="0 1 0"/>
          </body>
        </body>
        <body name="right_hip_roll_rotor">
          <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
          <joint name="right_hip_roll_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="0.0001" damping="6.499999999999999e-07" frictionloss="0.0203" axis="1 0 0"/>
        </body>
      </body>
      <body name="left_hip_yaw_rotor" pos="-0.02 0.085 -0.27105">
        <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
        <joint name="left_hip_yaw_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="3e-05" damping="2.5390625e-07" frictionloss="0.0203"/>
      </body>
      <body name="right_hip_yaw_rotor" pos="-0.02 -0.085 -0.27105">
        <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-12 1e-12 1e-12"/>
        <joint name="right_hip_yaw_rotor" solreffriction="0.0004" solimpfriction="0.999 0.9999" armature="3e-05" damping="2.5390625e-07" frictionloss="0.0203"/>
      </body>
    </body>
  </worldbody>

  <tendon>
    <fixed name="left_hip_yaw_spring" stiffness="20000" springlength="0">
      <joint joint="left_hip_yaw_rotor" coef="0.00625"/>
      <joint joint="left_hip_yaw" coef="-1"/>
    </fixed>
    <fixed name="left_hip_roll_spring" stiffness="30000" springlength="0">
      <joint joint="left_hip_roll_rotor" coef="0.01"/>
      <joint joint="left_hip_roll" coef="-1"/>
    </fixed>
    <fixed name="left_hip_pitch_spring" stiffness="30000" springlength="0">
      <joint joint="left_hip_pitch_rotor" coef="0.01"/>
      <joint joint="left_hip_pitch" coef="-1"/>
    </fixed>
    <fixed name="left_knee_spring" stiffness="50000" springlength="0">
      <joint joint="left_knee_rotor" coef="0.01"/>
      <joint joint="left_knee" coef="-1"/>
    </fixed>
    <fixed name="left_ankle_pitch_spring" stiffness="30000" springlength="0">
      <joint joint="left_ankle_pitch_rotor" coef="0.01"/>
      <joint joint="left_ankle_pitch" coef="-1"/>
    </fixed>
    <fixed name="left_ankle_roll_spring" stiffness="20000" springlength="0">
      <joint joint="left_ankle_roll_rotor" coef="0.00625"/>
      <joint joint="left_ankle_roll" coef="-1"/>
    </fixed>
    <fixed name="right_hip_yaw_spring" stiffness="20000" springlength="0">
      <joint joint="right_hip_yaw_rotor" coef="0.00625"/>
      <joint joint="right_hip_yaw" coef="-1"/>
    </fixed>
    <fixed name="right_hip_roll_spring" stiffness="30000" springlength="0">
      <joint joint="right_hip_roll_rotor" coef="0.01"/>
      <joint joint="right_hip_roll" coef="-1"/>
    </fixed>
    <fixed name="right_hip_pitch_spring" stiffness="30000" springlength="0">
      <joint joint="right_hip_pitch_rotor" coef="0.01"/>
      <joint joint="right_hip_pitch" coef="-1"/>
    </fixed>
    <fixed name="right_knee_spring" stiffness="50000" springlength="0">
      <joint joint="right_knee_rotor" coef="0.01"/>
      <joint joint="right_knee" coef="-1"/>
    </fixed>
    <fixed name="right_ankle_pitch_spring" stiffness="30000" springlength="0">
      <joint joint="right_ankle_pitch_rotor" coef="0.01"/>
      <joint joint="right_ankle_pitch" coef="-1"/>
    </fixed>
    <fixed name="right_ankle_roll_spring" stiffness="20000" springlength="0">
      <joint joint="right_ankle_roll_rotor" coef="0.00625"/>
      <joint joint="right_ankle_roll" coef="-1"/>
    </fixed>
  </tendon>

  <actuator>
    <dcmotor name="left_hip_yaw_motor" joint="left_hip_yaw_rotor" nsample="20" delay="0.004" motorconst="0.05" resistance="0.35" saturation="0.625" inductance="0 0.0007142857142857144" controller="1.8949640450091567 47.62564098094052 0.02222250188008815 0 0.14398006443392633 48" input="pos vel ff"/>
    <dcmotor name="left_hip_roll_motor" joint="left_hip_roll_rotor" nsample="20" delay="0.004" motorconst="0.07" resistance="0.15" saturation="1.6" inductance="0 0.0008" controller="6.31654681669719 158.75213660313506 0.08293214912410336 0 0.1411004631452478 48" input="pos vel ff"/>
    <dcmotor name="left_hip_pitch_motor" joint="left_hip_pitch_rotor" nsample="20" delay="0.004" motorconst="0.07" resistance="0.15" saturation="1.6" inductance="0 0.0008" controller="6.31654681669719 158.75213660313506 0.08293214912410336 0 0.1411004631452478 48" input="pos vel ff"/>
    <dcmotor name="left_knee_motor" joint="left_knee_rotor" nsample="20" delay="0.004" motorconst="0.06" resistance="0.1" saturation="3" inductance="0 0.001" controller="12.63309363339438 317.5042732062701 0.13653096491487338 0 0.09070744059337357 48" input="pos vel ff"/>
    <dcmotor name="left_ankle_pitch_motor" joint="left_ankle_pitch_rotor" nsample="20" delay="0.004" motorconst="0.07" resistance="0.15" saturation="1.6" inductance="0 0.0008" controller="6.31654681669719 158.75213660313506 0.08293214912410336 0 0.1411004631452478 48" input="pos vel ff"/>
    <dcmotor name="left_ankle_roll_motor" joint="left_ankle_roll_rotor" nsample="20" delay="0.004" motorconst="0.05" resistance="0.35" saturation="0.625" inductance="0 0.0007142857142857144" controller="1.8949640450091567 47.62564098094052 0.02222250188008815 0 0.14398006443392633 48" input="pos vel ff"/>
    <dcmotor name="right_hip_yaw_motor" joint="right_hip_yaw_rotor" nsample="20" delay="0.004" motorconst="0.05" resistance="0.35" saturation="0.625" inductance="0 0.0007142857142857144" controller="1.8949640450091567 47.62564098094052 0.02222250188008815 0 0.14398006443392633 48" input="pos vel ff"/>
    <dcmotor name="right_hip_roll_motor" joint="right_hip_roll_rotor" nsample="20" delay="0.004" motorconst="0.07" resistance="0.15" saturation="1.6" inductance="0 0.0008" controller="6.31654681669719 158.75213660313506 0.08293214912410336 0 0.1411004631452478 48" input="pos vel ff"/>
    <dcmotor name="right_hip_pitch_motor" joint="right_hip_pitch_rotor" nsample="20" delay="0.004" motorconst="0.07" resistance="0.15" saturation="1.6" inductance="0 0.0008" controller="6.31654681669719 158.75213660313506 0.08293214912410336 0 0.1411004631452478 48" input="pos vel ff"/>
    <dcmotor name="right_knee_motor" joint="right_knee_rotor" nsample="20" delay="0.004" motorconst="0.06" resistance="0.1" saturation="3" inductance="0 0.001" controller="12.63309363339438 317.5042732062701 0.13653096491487338 0 0.09070744059337357 48" input="pos vel ff"/>
    <dcmotor name="right_ankle_pitch_motor" joint="right_ankle_pitch_rotor" nsample="20" delay="0.004" motorconst="0.07" resistance="0.15" saturation="1.6" inductance="0 0.0008" controller="6.31654681669719 158.75213660313506 0.08293214912410336 0 0.1411004631452478 48" input="pos vel ff"/>
    <dcmotor name="right_ankle_roll_motor" joint="right_ankle_roll_rotor" nsample="20" delay="0.004" motorconst="0.05" resistance="0.35" saturation="0.625" inductance="0 0.0007142857142857144" controller="1.8949640450091567 47.62564098094052 0.02222250188008815 0 0.14398006443392633 48" input="pos vel ff"/>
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
    <key name="stand" qpos="0.0026849007468896686 -0.001468758682264543 1.022203537758048 1 -3.6678313846204096e-24 1.9197633043679217e-23 -1.9013608401606202e-25 7.479056085203008e-20 0.00227748191291241 -0.4087679227211198 0.8328315408365033 -0.4240636181153836 -0.00227748191291241 0 0 0 0 0 -2.2567038812865315e-19 0.0022774819129124206 -0.40876792272112006 0.832831540836504 -0.42406361811538396 -0.0022774819129124206 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
