"""Statistics of trial outcomes, pure functions tested on synthetic data: intervals (J, its
Wilson interval, paired differences, bootstraps, thresholds) and the onset of clogging."""
