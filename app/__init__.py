"""Puppet Studio: rig any 3D puppet model and perform it live with the mouse or a data glove."""

__version__ = "0.1.0"
