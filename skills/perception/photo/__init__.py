"""People, faces and clothing colours in real photographs (``athome describe``)."""
