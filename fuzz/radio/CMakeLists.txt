# LoRa link fuzz targets.
