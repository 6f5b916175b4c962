# The speech layer (docs/speech.md): VocalRequest (thesis §8.1.4) with pocketsphinx recognition and
# espeak-ng synthesis. Optional (DOMO_WITH_SPEECH); pocketsphinx and espeak-ng stay private.
if(DOMO_WITH_SPEECH)
  # pocketsphinx.pc names /usr/include/sphinxbase, which Debian does not ship (its headers are under
  # the multiarch include directory); CMake refuses imported targets with missing include paths.
  get_target_property(_ps_includes PkgConfig::POCKETSPHINX INTERFACE_INCLUDE_DIRECTORIES)
  set(_ps_existing "")
  foreach(dir IN LISTS _ps_includes)
    if(EXISTS "${dir}")
      list(APPEND _ps_existing "${dir}")
    endif()
  endforeach()
  set_property(TARGET PkgConfig::POCKETSPHINX PROPERTY INTERFACE_INCLUDE_DIRECTORIES "${_ps_existing}")
  pkg_get_variable(DOMO_POCKETSPHINX_MODELDIR pocketsphinx modeldir)
  if(NOT DOMO_POCKETSPHINX_MODELDIR)
    set(DOMO_POCKETSPHINX_MODELDIR /usr/share/pocketsphinx/model)
  endif()
  domo_add_layer(speech
    SOURCES vocabulary.cpp voice_activity.cpp speech_synthesizer.cpp command_recognizer.cpp
            recognition_worker.cpp vocal_request.cpp
    DEPENDS domo::robot domo::slate
    PRIVATE_LIBS PkgConfig::POCKETSPHINX PkgConfig::ESPEAKNG)
  pkg_get_variable(_espeak_libdir espeak-ng libdir)
  target_compile_definitions(domo_speech
    PRIVATE DOMO_POCKETSPHINX_MODELDIR="${DOMO_POCKETSPHINX_MODELDIR}"
            DOMO_ESPEAKNG_DATADIR="${_espeak_libdir}/espeak-ng-data"
    INTERFACE DOMO_HAVE_SPEECH=1)
endif()
