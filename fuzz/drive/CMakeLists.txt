# Motor-controller link fuzz targets.
