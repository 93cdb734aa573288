"""PyBullet simulation, the lowest layer of ``ecosystem`` and the only place that imports pybullet.

One world of robots: a lone episode is a world holding one robot, the arena a world holding many;
both step every robot with the same drive.

* ``pybullet_quiet`` (banner-free import), ``world`` (World, WorldSettings), ``build`` (BodyPlan ->
  multibody), ``boom`` (paper 000's lift and guide);
* ``drive`` (RobotDrive: the one per-robot control step: read, check, sense, control, send),
  ``validity`` (ValidityRules and the reasons a robot turns invalid), ``robot_state`` (a robot's
  physical state: snapshots, restores, link frames);
* ``episode`` (EpisodeSettings, Simulation, run_episode, recording_settings: a world with one
  robot for T seconds, with fitness), ``arena`` (ArenaWorld: walls and many robots);
* ``outcome`` (Outcome), ``fitness`` and ``walk_fitness`` (fitness functions and their terms),
  ``recording`` (the EpisodeRecorder hook and the recording rate), ``video``.

Rotations and forward kinematics are pure maths in :mod:`bodies.rotations` and
:mod:`bodies.kinematics`. Import the submodules directly.
"""
