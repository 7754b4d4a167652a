"""FMPy on the squall FMU (run by tests/fmu.rs): validate_fmu, a co-simulation along a
3-degree approach driven step by step through FMPy's FMU2Slave (rows printed for the Rust
test to hold to the library), simulate_fmu on the defaults, and a bad scenario path, which
must be fmi2Error at initialisation with the message through the logger.

usage: python fmpy_check.py SQUALL.fmu
"""
import math
import shutil
import sys

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

fmu = sys.argv[1]
problems = validate_fmu(fmu)
if problems:
    print("validate_fmu problems:", problems)
    sys.exit(1)
print("validate_fmu: no problems")

md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
inputs = ["x_m", "y_m", "z_m", "vn_m_s", "ve_m_s", "vd_m_s", "roll_rad", "pitch_rad", "yaw_rad"]
outputs = [v.name for v in md.modelVariables if v.causality == "output"]
unzipdir = extract(fmu)
messages = []


def logger(component, instance, status, category, message):
    messages.append(message.decode())


def slave(name):
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                  instanceName=name)
    s.instantiate(loggingOn=True, callbacks=None)
    return s


s = slave("approach")
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
gamma = math.radians(3.0)
h = 0.05
for k in range(600):
    t = k * h
    values = [-6000.0 + 77.0 * math.cos(gamma) * t, 5.0, -(6000.0 * math.tan(gamma) - 77.0 * math.sin(gamma) * t),
              77.0 * math.cos(gamma), 0.0, 77.0 * math.sin(gamma), 0.01, 0.02, 0.005]
    s.setReal([vr[n] for n in inputs], values)
    if k == 0:
        s.exitInitializationMode()
    else:
        s.doStep(currentCommunicationPoint=t - h, communicationStepSize=h)
    out = s.getReal([vr[n] for n in outputs])
    print("step," + ",".join(repr(v) for v in [t] + values + out))
s.terminate()
s.freeInstance()

result = simulate_fmu(fmu, stop_time=1.0, output_interval=0.1, output=outputs)
print("simulate_fmu rows:", len(result))

# A bad scenario path: fmi2Error at initialisation, the message through the logger.
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE, \
    fmi2CallbackFreeMemoryTYPE, fmi2StepFinishedTYPE
from fmpy.fmi1 import FMICallException

bad = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName="bad")
callbacks = fmi2CallbackFunctions()
callbacks.logger = fmi2CallbackLoggerTYPE(logger)
callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(0)
callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(0)
callbacks.stepFinished = fmi2StepFinishedTYPE(0)
bad.instantiate(callbacks=callbacks)
bad.setString([vr["scenario"]], ["/no/such/scenario.toml"])
bad.enterInitializationMode()
try:
    bad.exitInitializationMode()
    print("bad scenario: exitInitializationMode succeeded")
    sys.exit(1)
except FMICallException as e:
    print("bad scenario: fmi2Error:", e)
print("logger:", " | ".join(messages))
if not any("no/such/scenario.toml" in m for m in messages):
    sys.exit(1)
bad.freeInstance()
shutil.rmtree(unzipdir, ignore_errors=True)
