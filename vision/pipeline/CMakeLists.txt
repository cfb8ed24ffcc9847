# Frames in, face events out: detection, identification and localization wired in the order of
# paper 1 §4.2, and the enrolled people kept in step with the database.
sigtrack_add_module_part(vision pipeline
  SOURCES src/face_pipeline.cpp
  DEPS sigtrack::vision_detection sigtrack::vision_localization sigtrack::vision_identification
       sigtrack::vision_facedb sigtrack::proto sigtrack::clock sigtrack::config
       sigtrack::video_sources
  PRIVATE_DEPS fmt::fmt)
