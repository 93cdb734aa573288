"""PyBullet simulation, the only place that imports pybullet.

``pybullet_quiet`` (banner-free import), ``world`` (World, WorldSettings), ``build`` (BodyPlan ->
multibody), ``episode`` (EpisodeSettings, Simulation, run_episode, Outcome), ``fitness`` (speed,
validity), ``kinematics`` (numpy forward kinematics for recordings). Import the submodules
directly.
"""
