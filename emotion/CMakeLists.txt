# mien::emotion: personality, mood and emotion (Egges, Kshirsagar and Magnenat-Thalmann 2004),
# OCC appraisal and expression FAP profiles. Uses mien::config (YAML models) and no other module;
# nlohmann-json only for state persistence.
find_package(nlohmann_json CONFIG REQUIRED)
mien_module(emotion SOURCES names.cpp model.cpp model_defaults.cpp personality.cpp events.cpp engine.cpp simulation.cpp state_json.cpp
            LIBS mien::config)
target_link_libraries(mien_emotion PRIVATE nlohmann_json::nlohmann_json)
