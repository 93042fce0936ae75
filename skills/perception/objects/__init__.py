"""Objects the camera's object detector finds: where they stand on a piece of furniture."""
