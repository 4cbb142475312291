# tests of dem/ are added here
