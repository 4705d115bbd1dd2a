find_package(Eigen3 REQUIRED)
add_library(neckval_sim STATIC simulate.cpp rosenbrock.cpp)
target_link_libraries(neckval_sim PUBLIC neckval_model PRIVATE neckval_warnings Eigen3::Eigen)
