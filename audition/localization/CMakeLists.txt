# audition/localization: head models (epipolar, free field, rigid sphere, SOFA, calibration
# table), the paper's IPD/IID/Dempster-Shafer localizer and the GCC-PHAT baseline (issue 4,
# Processing step 5). The SOFA and calibration readers are its only file I/O.
sigtrack_add_module_part(audition localization
  SOURCES
    src/localization_config.cpp
    src/interaural_model.cpp
    src/rigid_sphere.cpp
    src/sofa_table.cpp
    src/calibration_file.cpp
    src/localizer.cpp
    src/direction_clusters.cpp
  DEPS sigtrack::config sigtrack::geometry
  PRIVATE_DEPS Boost::headers PkgConfig::MYSOFA PkgConfig::FFTW3F yaml-cpp Eigen3::Eigen)
