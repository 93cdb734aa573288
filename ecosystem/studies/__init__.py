"""The papers' experiments as code: one module per study (LocoKit of paper 000, ...)."""
