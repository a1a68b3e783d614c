# The multi-robot CSI simulator (issue: csi-capture without a robot).
