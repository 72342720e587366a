"""Studies beyond the paper's figures, each run by the rules through pipeclog.cli.studies.

    runner          the one per-trial runner every study uses (a spec -> a runs dataset)
    convergence/    the knob screening: design, stats, report, figure
    power/          J with power: design, stats, report, figure, store (the archive of
                    finished jobs), interim
    accuracy        error measures that need no sampling, per engine setting
    speed_accuracy  the page both make: figures/speed_accuracy.png, speed_accuracy.md
    contact         the contact-model study's tables
    bench/          `pipeclog bench`: workloads, measure, projection, printout
    solverdump      a step's local contact problem taken out of a trial

Imports go one way: runner and the designs at the bottom, then stats, report and figure,
then store and interim, the page, and the command lines (pipeclog.cli.studies) on top.
"""
