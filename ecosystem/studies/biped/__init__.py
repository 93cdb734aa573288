"""The experiments of paper 003 (Luo, Wang, Wu) on the simulated biped: the surrogate framework
against hill climbing and the hand-tuned walking pattern (:mod:`.experiments`)."""
