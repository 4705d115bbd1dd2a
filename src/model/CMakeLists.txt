# Pure data and force laws (no Simbody): usable by io/, score/, diagnose/.
add_library(neckval_model_spec STATIC spec.cpp force_laws.cpp drive.cpp spatial_laws.cpp muscle_hill.cpp suggest.cpp
            channel_quantities.cpp requirement_kinds.cpp)
target_include_directories(neckval_model_spec PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(neckval_model_spec PUBLIC neckval_signal PRIVATE neckval_warnings fmt::fmt)

# The Simbody builder.
find_package(Eigen3 REQUIRED)
add_library(neckval_model STATIC builder.cpp builder_channels.cpp builder_spatial.cpp equilibrium.cpp section_loads.cpp)
target_link_libraries(neckval_model PUBLIC neckval_model_spec neckval_simbody PRIVATE neckval_warnings Eigen3::Eigen fmt::fmt)
