# wsr-localizer.
wsr_add_service(localizer wsr-localizer SOURCES src/main.cpp src/localizer_app.cpp LIBS wsr_localization)
