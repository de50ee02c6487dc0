"""streamface: real-time facial expression retargeting with a Waters-style muscle model."""

__version__ = "0.1.0"
