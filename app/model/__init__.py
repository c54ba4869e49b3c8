"""The puppet document: plain Python + numpy, no Qt (a test proves it)."""

from app.model.errors import MeshVolumeError, PuppetFileError
from app.model.puppet import Hull, InnerLayer, InnerLayerParameters, Puppet

__all__ = ["Hull", "InnerLayer", "InnerLayerParameters", "MeshVolumeError", "Puppet",
           "PuppetFileError"]
