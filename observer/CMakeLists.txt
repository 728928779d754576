# The Observer: colour blobs → raw pixel points on an overwrite board; calibration; metrics.
# (Owned by the Observer work; replace freely.)
