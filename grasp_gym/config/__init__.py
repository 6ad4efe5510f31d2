"""Config machinery: checks on the numbers of a finished config."""
