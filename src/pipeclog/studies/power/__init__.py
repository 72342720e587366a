"""J with power: the presets and candidate settings against a reference, paired, hundreds
of trials a scene (config block ``power:``, config/speed_accuracy.yaml).

    design   the settings, scenes and jobs of a config's block and each job's spec (no I/O)
    stats    the jobs' runs (pipeclog.studies.runner) -> the study dataset; the verdicts
    report   the study dataset -> paper_checks/speed_accuracy_power.md and its section of
             paper_checks/speed_accuracy.md
    figure   the study dataset -> panels (a) and (b) of figures/speed_accuracy.png
    store    the archive of finished jobs (paper_checks/power/): pack, restore, status
    interim  the per-scene table over the archived jobs of a study not yet finished

Run by the rules of workflow/rules/power.smk (``pipeclog power run|report``, ``pipeclog
accuracy``, ``pipeclog power-archive pack|status|interim``).
"""
