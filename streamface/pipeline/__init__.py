"""The running pipeline: the retargeter (frame -> target image), its timing, and the one frame loop."""
