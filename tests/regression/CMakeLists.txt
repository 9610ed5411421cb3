# Regression tests that run the dem executable on shipped configs.
