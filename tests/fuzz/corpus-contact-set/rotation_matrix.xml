<?xml version="1.0"?>
<!-- Fuzz seed: one contact given by a rotation matrix, one acceleration, comments. -->
<data><robot name="seed"><Mass mass="2.5"/><NumFeet n_feet="1"/>
<ContactPoint name="c"><friction mu="0.8"/><flim fmax="100" fmin="1"/>
<matrix name="position" row="3" column="1"><line><v>0.1</v></line><line><v>-0.2</v></line><line><v>0</v></line></matrix>
<matrix name="rotation" row="3" column="3"><line><v>1</v><v>0</v><v>0</v></line><line><v>0</v><v>1</v><v>0</v></line><line><v>0</v><v>0</v><v>1</v></line></matrix>
<contactType type="support"/></ContactPoint></robot>
<accelerations><matrix row="3" column="1"><line><v>0.5</v></line><line><v>0</v></line><line><v>-9.81</v></line></matrix></accelerations></data>
