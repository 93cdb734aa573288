"""The hexapod study of paper 002 (Barfoot, Earon, D'Eleuterio 2006), by job.

* :mod:`~ecosystem.studies.hexapod.tripod`: the tripod detector (eqs. 1-2);
* :mod:`~ecosystem.studies.hexapod.automaton`: the pure automaton experiment (sec. 4, no
  physics);
* :mod:`~ecosystem.studies.hexapod.walking`: the simulated hexapod walking with lookup tables
  (trials, the GA on the robot of sec. 5, cooperative Q-learning of sec. 6-7);
* :mod:`~ecosystem.studies.hexapod.gait_plot`: convergence, odometer and gait-diagram plots.
"""
