# src/io: files and formats on disk (DICOM through DCMTK, PNG, the case
# library). May use src/core; never GL, SDL or input.
