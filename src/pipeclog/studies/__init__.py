"""Studies beyond the paper's figures: the engine's accuracy knobs and the power study, error
measures without sampling, the contact-model study, the bench, and solver problem dumps."""
