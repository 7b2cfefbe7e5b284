# sample_data: targets are added here as the components land.
