"""The ``robustlv`` command line: one module per subcommand, wired in :mod:`robustlv.cli.main`."""
