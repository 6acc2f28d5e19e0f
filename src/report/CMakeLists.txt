# The reproduction's files: tidy CSV, summary.json, gnuplot figures, report.md / report.html.
file(GLOB report_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
staygo_module(report SOURCES ${report_sources} DEPS staygo_experiments staygo_app staygo_sim staygo_core
              LIBS fmt::fmt nlohmann_json::nlohmann_json)
