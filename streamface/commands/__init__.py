"""The CLI commands: each wires library modules for one job; only `streamface.cli` imports them."""
