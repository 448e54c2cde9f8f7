volfocus_add_test(CoreTest pure
  SOURCES
    AssertTest.cpp
    AttenuationTest.cpp
    AxisMappingTest.cpp
    BodyMaskTest.cpp
    CameraTest.cpp
    CaseDefaultsTest.cpp
    CommandLineTest.cpp
    CtaPhantomTest.cpp
    DisplayedBlockGridTest.cpp
    DomeNeckRatioTest.cpp
    EffectLutTest.cpp
    EmptySpaceMapTest.cpp
    FocusContextTest.cpp
    FocusRegionTest.cpp
    HalfTest.cpp
    HighlightingTest.cpp
    LutFileTest.cpp
    MappingPropertyTest.cpp
    ReferenceRendererTest.cpp
    RenderPresetTest.cpp
    ShadingTest.cpp
    SliceScreenTest.cpp
    TextWordsTest.cpp
    TransferFunctionTest.cpp
    VolumeTest.cpp
  LIBS volfocus::core)
