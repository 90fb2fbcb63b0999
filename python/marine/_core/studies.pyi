# Stubs of marine._core.studies (crates/marine-py/src/studies/): the thesis experiments.
