# bench: targets are added here as the components land.
