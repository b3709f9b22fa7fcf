"""The thesis's plants, sensors and controllers, written as hybrid systems."""

from hybrid import __version__ as __version__
