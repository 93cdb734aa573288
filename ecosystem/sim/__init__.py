"""PyBullet simulation, the lowest layer of ``ecosystem`` and the only place that imports pybullet.

``pybullet_quiet`` (banner-free import), ``world`` (World, WorldSettings), ``build`` (BodyPlan ->
multibody), ``episode`` (EpisodeSettings, Simulation, run_episode, recording_settings),
``outcome`` (Outcome), ``recording`` (the EpisodeRecorder hook and the recording rate),
``fitness`` (speed, validity), ``kinematics`` (numpy forward kinematics for recordings). Import
the submodules directly.
"""
