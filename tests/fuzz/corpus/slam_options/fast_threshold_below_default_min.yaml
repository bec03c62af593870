# orb.fast_threshold below the default min_fast_threshold (7), which is
# then not checked against it: OrbExtractor::Options::Check() fails.
orb:
  fast_threshold: 2
