"""Plant-side I/O blocks, one class per device type (cell.sim.blocks.base.DeviceIO).

Each block owns its device's sensing and actuation in MjData and its signals, declared once as
data (cell.io_decl); the plant runs every block's hooks in a fixed order once per PLC scan (the
safety devices' blocks are run by cell.compose.safety.SafetyIO, right after the plant's).
"""
