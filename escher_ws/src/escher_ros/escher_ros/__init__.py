"""rclpy helpers shared by the escher node packages (escher_core never imports this)."""
