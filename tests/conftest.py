# The validation table at the end of ./mpsfem validate, and its `benchmark` marker and `measured` fixture.
pytest_plugins = ["validation_summary"]
