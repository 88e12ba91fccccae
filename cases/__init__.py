"""The shipped case files (YAML): the examples users start from, listed by the service under their stem."""
