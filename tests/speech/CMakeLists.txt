# Speech tests (label speech): real espeak-ng and pocketsphinx, no mocks (docs/speech.md).
if(TARGET domo_speech)
  domo_add_test(NAME speech LABEL speech
    SOURCES vocabulary_test.cpp voice_activity_test.cpp synthesizer_test.cpp recognizer_test.cpp vocal_request_test.cpp
    LIBS domo::speech domo::robot)
endif()
