# Scenario suites with machine-checked goals, the runner, per-term spatial accuracy, reports and
# plots (OpenCV).
find_package(Threads REQUIRED)

placewise_module(eval
  SOURCES plots.cc runner.cc scenario.cc spatial.cc
  HEADERS plots.h runner.h scenario.h spatial.h
  DEPENDS placewise::agent placewise::solver placewise::constraints placewise::scene
  PRIVATE_DEPENDS placewise::render nlohmann_json::nlohmann_json opencv_core opencv_imgproc
                  Threads::Threads)
