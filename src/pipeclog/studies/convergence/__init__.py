"""Speed against accuracy, the knob screening: the engine's accuracy knobs (dt, tol,
max_iter, check_every, order, theta, cold start) each changed alone from a base preset, on
reference scenes, against the finest setting.

    design   the settings of a config's ``convergence:`` block and their specs (no I/O)
    stats    the settings' runs (pipeclog.studies.runner) -> the study dataset
    report   the study dataset -> the knob sections of paper_checks/speed_accuracy.md
    figure   the study dataset -> the knob panel of figures/speed_accuracy.png

Run by the rules of workflow/rules/convergence.smk (``pipeclog convergence run|report``);
the page itself is pipeclog.studies.speed_accuracy.
"""
