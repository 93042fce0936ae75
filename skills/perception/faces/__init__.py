"""Faces: the :class:`~.encoder.FaceEncoder` interface (face boxes and 128-D encodings in an
image), dlib's encoder when the ``faces`` extra is installed (:mod:`.dlib_encoder`), the
faces a camera port supplies with its frames (:mod:`.frame_faces`), and the assignment of
faces to pose detections by their head box (:mod:`.head_box`). Naming and enrolment are in
:mod:`world_model.face_gallery`. Everything works without an encoder: people then have no
face encoding and the tracker leaves the face term out."""
