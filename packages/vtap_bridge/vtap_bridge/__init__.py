"""vtap_bridge: the vtap topics live on the Foxglove WebSocket protocol (foxglove-sdk), for dashboards."""
