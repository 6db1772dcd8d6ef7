"""The paper's studies, the accuracy study and the injection runner."""
