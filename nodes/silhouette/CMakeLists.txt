# silhouette: silhouette-based pose (seed 4.4, "Pose2D3D"): the sim objects'
# surface models sampled on a (phi1, phi2) grid, their low-pass twist
# representation (2D Fourier, Hartley and quaternionic Fourier transforms, by
# FFTW), 3D silhouettes and the point-line pose in twist coordinates.
# visatec_silhouette needs no engine; visatec_silhouette_nodes holds the node
# silhouette.Pose (module silhouette.so).
visatec_area_sources(ALGORITHMS NODES)
visatec_library(visatec_silhouette SOURCES ${ALGORITHMS}
  PUBLIC_DEPS visatec_formats opencv_core Eigen3::Eigen
  PRIVATE_DEPS opencv_imgproc opencv_calib3d PkgConfig::FFTW3 TBB::tbb)
visatec_library(visatec_silhouette_nodes SOURCES ${NODES}
  PUBLIC_DEPS visatec_engine visatec_silhouette)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
