# semantic.geo_refit_after below the default geo_refit_best (5), which was
# then not checked against it: GeoPositioner::Options::Check() failed.
semantic:
  geo_refit_after: 2
