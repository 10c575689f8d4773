# End-to-end tests of the command line (added by the CLI work).
