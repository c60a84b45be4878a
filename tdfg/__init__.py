"""tdfg: a MuJoCo testbed for tuned, flexure-mounted (dynamically tuned) gyroscopes."""

__version__ = "0.1.0"
