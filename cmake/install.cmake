# Installation: the libraries with their exported targets (antservo::linear,
# antservo::physics, antservo::nonlinear, antservo::antservo), the headers under
# include/antservo/ (#include <antservo/linear/rate_loop_model.hpp>), the program,
# the built-in models, scenarios and studies under share/antservo/, the CMake
# package files and a pkg-config file. A consumer: find_package(antservo REQUIRED)
# and target_link_libraries(app PRIVATE antservo::antservo).
include(CMakePackageConfigHelpers)

install(TARGETS antservo_linear antservo_physics antservo_cvode antservo_nonlinear antservo_all
        EXPORT antservoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS antservo antservo_machine RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/antservo
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/antservo/models FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/antservo/config)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/antservo)

set(_cfgdir ${CMAKE_INSTALL_LIBDIR}/cmake/antservo)
install(EXPORT antservoTargets NAMESPACE antservo:: DESTINATION ${_cfgdir})
set(ANTSERVO_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/antservo)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/antservoConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/antservoConfig.cmake INSTALL_DESTINATION ${_cfgdir}
                              PATH_VARS ANTSERVO_DATA_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/antservoConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/antservoConfig.cmake ${PROJECT_BINARY_DIR}/antservoConfigVersion.cmake DESTINATION ${_cfgdir})

configure_file(${PROJECT_SOURCE_DIR}/cmake/antservo.pc.in ${PROJECT_BINARY_DIR}/antservo.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/antservo.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
