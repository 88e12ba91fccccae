"""The droplab service and its command line."""
