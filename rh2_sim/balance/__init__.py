"""The walk's balance stabilizer on measured state: a CoM/DCM estimator from the encoders
and the trunk IMU, the measured ZMP from the ankle force/torque sensors, DCM tracking with
ZMP feedback and ankle CoP admittance (:mod:`rh2_sim.balance.law`), mapped to joint
corrections by Jacobians precomputed along the plan (:mod:`rh2_sim.balance.linearisation`),
run before each control tick (:mod:`rh2_sim.balance.stabilizer`)."""
