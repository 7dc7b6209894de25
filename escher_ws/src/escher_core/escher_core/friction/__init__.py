"""The ESCHER friction estimation pipeline (thesis Section 5.4).

Sensor ticks (ankle wrenches, IMU, joint states, base odometry) -> hand force by eq. 5.3
(`hand_force`), with the CoG acceleration fused from the IMU and the kinematics
(`cog_acceleration`) and low-pass filtered force data (`filters`) -> thesis Algorithm 1
(`escher_core.estimation.algorithm1`). `pipeline.FrictionPipeline` runs it tick by tick, the same
code live in the friction_estimator node and offline over a bag (`offline`).
"""
