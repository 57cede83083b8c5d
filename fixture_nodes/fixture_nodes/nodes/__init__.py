"""The ROS 2 nodes, one per module, each its own console entry point: parameters,
subscriptions, conversions and diagnostics around the model library."""
