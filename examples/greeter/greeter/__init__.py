"""An example athome task package: greet whoever rings and tell them the time."""
