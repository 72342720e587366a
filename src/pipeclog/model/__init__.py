"""The pipe's model above the engine: engine settings and presets, the paper's protocol
(placement, seeds, batches), hand-built scenes, per-trial observables, probes, and the soft
contact model's settings."""
