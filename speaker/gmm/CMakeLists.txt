# Diagonal Gaussian mixtures on Eigen: EM by binary splitting (the background model), MAP
# adaptation of the means (Reynolds et al. 2000) and top-C likelihood-ratio scoring.
sigtrack_add_module_part(speaker gmm SOURCES src/gmm.cpp src/em.cpp src/map_adaptation.cpp
  src/speaker_scorer.cpp)
