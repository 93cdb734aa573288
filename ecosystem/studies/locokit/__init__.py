"""The LocoKit study of paper 000, by job.

* :mod:`~ecosystem.studies.locokit.legs`: leg-design optimization (SPSA on the stick lengths,
  eq. 8; kinematics only, never simulates);
* :mod:`~ecosystem.studies.locokit.robot`: the quadruped learning online in one persistent
  simulation (Hopf CPG, SPSA on the phase shifts, reward windows, falls, failures);
* :mod:`~ecosystem.studies.locokit.recording`: a robot's life as one Rerun recording;
* :mod:`~ecosystem.studies.locokit.experiments`: the paper's experiments (Table 1, sec. 6.2,
  sec. 6.3-6.4), run by ``tol locokit``.
"""
