# priors: Wulff shapes (anisotropic surface costs), their projections, the
# prior file saying which shape each label transition uses, and the training
# of parametric priors from labelled surfaces (docs/priors.md).
semrec_add_library(priors
  SOURCES builtin_priors.cc polytope.cc wulff_shape.cc prior_set.cc prior_file.cc
          sphere_integral.cc psi_model.cc train_samples.cc train_prior.cc train_prior_io.cc train_prior_run.cc prior_plot.cc
          object_prior_directions.cc object_prior.cc object_prior_train.cc object_prior_mesh.cc object_prior_io.cc
          object_prior_lookup.cc object_prior_plot.cc object_prior_projection.cc
  HEADERS builtin_priors.h polytope.h wulff_shape.h prior_set.h
          sphere_integral.h psi_model.h train_samples.h train_prior.h train_prior_run.h prior_plot.h
          object_prior_directions.h object_prior.h object_prior_mesh.h object_prior_io.h
          object_prior_lookup.h object_prior_plot.h object_prior_projection.h
  PUBLIC_DEPS semrec::engine Eigen3::Eigen
  PRIVATE_DEPS semrec_opencv OpenVDB::openvdb assimp::assimp)
